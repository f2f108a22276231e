//! The committed header must be exactly what cbindgen generates from the current sources.
//! Regenerate after an API change with
//! `HIALPHA_UPDATE_HEADER=1 cargo test -p hialpha-ffi --test header_drift`.

use std::path::Path;

fn generate() -> Vec<u8> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("reading {}: {e}", root.join("cbindgen.toml").display()));
    // with_src parses this crate's sources (following `mod` declarations) without running
    // `cargo metadata`, so the test needs neither the network nor the cargo lock.
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/lib.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen failed on ffi/src: {e}"));
    let mut out = Vec::new();
    bindings.write(&mut out);
    out
}

#[test]
fn committed_header_matches_the_sources() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/hialpha.h");
    let fresh = generate();
    if std::env::var_os("HIALPHA_UPDATE_HEADER").is_some() {
        let tmp = path.with_extension("h.tmp");
        std::fs::write(&tmp, &fresh).expect("write temporary header");
        std::fs::rename(&tmp, &path).expect("rename header into place");
        return;
    }
    let committed =
        std::fs::read(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    if committed != fresh {
        let c = String::from_utf8_lossy(&committed);
        let f = String::from_utf8_lossy(&fresh);
        let first = c
            .lines()
            .zip(f.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| c.lines().count().min(f.lines().count()));
        panic!(
            "{} is stale: first difference at line {} (committed {:?}, generated {:?}); \
             regenerate with HIALPHA_UPDATE_HEADER=1 cargo test -p hialpha-ffi --test header_drift",
            path.display(),
            first + 1,
            c.lines().nth(first).unwrap_or("<end>"),
            f.lines().nth(first).unwrap_or("<end>"),
        );
    }
}
