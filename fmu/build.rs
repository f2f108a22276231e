//! Build script of hialpha-fmu.
//!
//! 1. Chooses the model compiled into the FMU: the core's shipped default, or the `model.rs`
//!    named by the environment variable `HIALPHA_FMU_MODEL_RS` (what `hialpha identify`
//!    wrote; `cargo xtask fmu --model PATH` sets it). The chosen file is exposed to the crate
//!    as `OUT_DIR/user_model.rs` (see `includable`) with the cfg `hialpha_user_model`.
//! 2. Derives the FMU's GUID / instantiationToken from the content that defines the FMU's
//!    behaviour: SHA-256 over the sources that shape modelDescription.xml (variable table,
//!    plant defaults, log categories, XML writer), the model source and the crate version. Same model and table => same token; any change => a new token, so an importer
//!    never mixes a modelDescription.xml with a binary of another model.
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    println!("cargo::rustc-check-cfg=cfg(hialpha_user_model)");
    println!("cargo::rerun-if-env-changed=HIALPHA_FMU_MODEL_RS");
    // Everything that shapes modelDescription.xml besides the token: the variable table, the
    // code that derives start values and descriptions from the model set, the log categories
    // and the XML writer itself.
    let mut h = hash_sources(
        &manifest,
        &[
            "src/variables.rs",
            "src/plant.rs",
            "src/fmu_plant.rs",
            "src/logger.rs",
            "src/model_description.rs",
        ],
    );
    // The aircraft FMU: its table and plant, and the core's aircraft (data and dynamics).
    let mut ha = hash_sources(
        &manifest,
        &[
            "src/variables.rs",
            "src/aircraft_variables.rs",
            "src/aircraft_plant.rs",
            "src/fmu_plant.rs",
            "src/logger.rs",
            "src/model_description.rs",
        ],
    );
    let aircraft_dir = manifest.join("../core/src/aircraft");
    println!("cargo::rerun-if-changed={}", aircraft_dir.display());
    let mut core_files: Vec<PathBuf> = std::fs::read_dir(&aircraft_dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    core_files.sort();
    for f in &core_files {
        println!("cargo::rerun-if-changed={}", f.display());
        ha.update(b"\0core\0");
        ha.update(read(f));
    }
    println!(
        "cargo::rustc-env=HIALPHA_AIRCRAFT_FMU_TOKEN={}",
        guid(ha.finalize().as_slice())
    );

    let model_files: Vec<PathBuf> = match std::env::var_os("HIALPHA_FMU_MODEL_RS") {
        Some(p) if !p.is_empty() => {
            let p = PathBuf::from(p);
            let p = if p.is_absolute() {
                p
            } else {
                std::env::current_dir().expect("cwd").join(p)
            };
            if !p.is_file() {
                panic!("HIALPHA_FMU_MODEL_RS = {} is not a file", p.display());
            }
            println!("cargo::rustc-cfg=hialpha_user_model");
            let out =
                PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR")).join("user_model.rs");
            std::fs::write(&out, includable(&String::from_utf8_lossy(&read(&p))))
                .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
            vec![p]
        }
        _ => default_model_files(&manifest),
    };
    for f in &model_files {
        println!("cargo::rerun-if-changed={}", f.display());
        h.update(b"\0model\0");
        h.update(read(f));
    }
    println!(
        "cargo::rustc-env=HIALPHA_FMU_TOKEN={}",
        guid(h.finalize().as_slice())
    );
}

/// SHA-256 over the named crate sources (name, NUL, content each) and the crate version.
fn hash_sources(manifest: &Path, rels: &[&str]) -> Sha256 {
    let mut h = Sha256::new();
    for rel in rels {
        let f = manifest.join(rel);
        println!("cargo::rerun-if-changed={}", f.display());
        h.update(rel.as_bytes());
        h.update(b"\0");
        h.update(read(&f));
    }
    h.update(b"\0version\0");
    h.update(
        std::env::var("CARGO_PKG_VERSION")
            .unwrap_or_default()
            .as_bytes(),
    );
    h
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` of the first 128 bits of a digest.
fn guid(d: &[u8]) -> String {
    let hex: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The source files of the core's shipped default model (the file and, if the core splits
/// it, its directory).
fn default_model_files(manifest: &Path) -> Vec<PathBuf> {
    let core = manifest.join("../core/src");
    let mut files = vec![core.join("default_model.rs")];
    let dir = core.join("default_model");
    println!("cargo::rerun-if-changed={}", dir.display());
    if let Ok(rd) = std::fs::read_dir(&dir) {
        let mut more: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file())
            .collect();
        more.sort();
        files.extend(more);
    }
    files
}

/// The user's `model.rs` made includable in this crate: inner doc comments (`//!`, not
/// allowed in `include!`) become plain comments, and `crate::` (the core, where the file is
/// designed to live) becomes `hialpha_core::`. Nothing else changes.
fn includable(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    for line in src.lines() {
        let t = line.trim_start();
        let line = if t.starts_with("//!") {
            line.replacen("//!", "//", 1)
        } else {
            line.to_owned()
        };
        let line = if line.trim_start().starts_with("//") {
            line
        } else {
            line.replace("crate::", "hialpha_core::")
        };
        out.push_str(&line);
        out.push('\n');
    }
    out
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}
