//! Building the FMUs.
//!
//! `cargo xtask fmu` builds the shared library of hialpha-fmu for x86-64 Linux, x86-64
//! Windows (x86_64-pc-windows-gnu, mingw-w64) and aarch64 Linux (gcc-aarch64-linux-gnu) in the
//! `dist` profile (stripped, fat LTO) and writes, under `<target>/fmu/` (the cargo target
//! directory, so CARGO_TARGET_DIR is honoured):
//! - `hialpha_aero.fmu` (FMI 2.0: `binaries/linux64/hialpha_aero.so`,
//!   `binaries/win64/hialpha_aero.dll`),
//! - `hialpha_aero-fmi3.fmu` (FMI 3.0: `binaries/x86_64-linux`, `binaries/x86_64-windows`,
//!   `binaries/aarch64-linux`),
//! - `hialpha_aero-aarch64.fmu` (FMI 2.0 for aarch64 Linux: fmpy and the FMI Library load FMI
//!   2.0 binaries of any 64-bit Linux from `binaries/linux64`, which the x86-64 build holds in
//!   `hialpha_aero.fmu`),
//! - `hialpha_aircraft.fmu`, `hialpha_aircraft-fmi3.fmu` and `hialpha_aircraft-aarch64.fmu`,
//!   the 6-DOF aircraft (the same crate built again with the cargo feature `aircraft`; not with
//!   `--model`).
//!
//! Every FMU has `documentation/index.html` (variables, units, model choices, sources).
//! `--host-only` builds the x86-64 Linux binaries alone (no cross tools needed).
//!
//! `--model PATH/model.rs` compiles a user's identified model (the `model.rs` that
//! `hialpha identify` writes) into the FMU instead of the core's default: the build script of
//! hialpha-fmu reads it through `HIALPHA_FMU_MODEL_RS`, and the GUID changes with it.
//! The XML is printed by `hialpha-fmu-tool`, built from the same model, so binary and
//! modelDescription.xml always come from the same model.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

const MODEL_ENV: &str = "HIALPHA_FMU_MODEL_RS";

pub fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask has a parent")
        .to_path_buf()
}

/// The cargo target directory as cargo itself resolves it (env, config, default).
pub fn target_dir() -> Result<PathBuf> {
    let out = cargo()
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(workspace_root())
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).context("parsing cargo metadata")?;
    let t = v["target_directory"]
        .as_str()
        .context("cargo metadata has no target_directory")?;
    Ok(PathBuf::from(t))
}

/// A platform the FMUs carry a binary for: the Rust target, the directory under `binaries/`
/// in an FMI 2.0 and an FMI 3.0 FMU, the file cargo writes, the cross tools it needs.
#[derive(Debug)]
struct Platform {
    triple: &'static str,
    /// FMI 2.0 directory. Both fmpy and the FMI Library look for FMI 2.0 binaries of 64-bit
    /// Linux in `linux64`, whatever the processor, so the aarch64 build goes into FMUs of its
    /// own (`-aarch64.fmu`, `fmi2_fmu` below), where it takes that name.
    fmi2: &'static str,
    /// The suffix of the FMI 2.0 FMU of its own, if the platform's binary cannot share the
    /// main FMI 2.0 FMU.
    fmi2_fmu: Option<&'static str>,
    fmi3: &'static str,
    cargo_file: &'static str,
    ext: &'static str,
    /// `(cargo's linker variable, program)` when rustc's default linker is not the right one.
    linker: Option<(&'static str, &'static str)>,
    /// The C cross compiler that links it (checked before building).
    cc: &'static str,
}

const LINUX_X86_64: Platform = Platform {
    triple: "x86_64-unknown-linux-gnu",
    fmi2: "linux64",
    fmi2_fmu: None,
    fmi3: "x86_64-linux",
    cargo_file: "libhialpha_fmu.so",
    ext: "so",
    linker: None,
    cc: "cc",
};
const WINDOWS_X86_64: Platform = Platform {
    triple: "x86_64-pc-windows-gnu",
    fmi2: "win64",
    fmi2_fmu: None,
    fmi3: "x86_64-windows",
    cargo_file: "hialpha_fmu.dll",
    ext: "dll",
    linker: None,
    cc: "x86_64-w64-mingw32-gcc",
};
const LINUX_AARCH64: Platform = Platform {
    triple: "aarch64-unknown-linux-gnu",
    fmi2: "linux64",
    fmi2_fmu: Some("aarch64"),
    fmi3: "aarch64-linux",
    cargo_file: "libhialpha_fmu.so",
    ext: "so",
    linker: Some((
        "CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER",
        "aarch64-linux-gnu-gcc",
    )),
    cc: "aarch64-linux-gnu-gcc",
};

/// Every platform, the host first.
const PLATFORMS: [&Platform; 3] = [&LINUX_X86_64, &WINDOWS_X86_64, &LINUX_AARCH64];

/// Fail early, naming what to install, when a cross tool or Rust target is missing.
fn check_platform(p: &Platform) -> Result<()> {
    let found = Command::new(p.cc)
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !found {
        bail!(
            "{} not found: the {} binaries need it (scripts/setup.sh installs it; \
             `cargo xtask fmu --host-only` builds the x86-64 Linux binaries alone)",
            p.cc,
            p.triple
        );
    }
    if let Ok(out) = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
    {
        let list = String::from_utf8_lossy(&out.stdout);
        if out.status.success() && !list.lines().any(|l| l.trim() == p.triple) {
            bail!(
                "Rust target {} not installed: `rustup target add {}` (scripts/setup.sh does it)",
                p.triple,
                p.triple
            );
        }
    }
    Ok(())
}

/// The FMU's shared library for `p` in the `dist` profile (stripped, fat LTO; see the
/// workspace Cargo.toml), with `model` compiled in (or the default); `aircraft` selects the
/// aircraft plant (cargo feature). Only the cdylib is built.
fn build_library(p: &Platform, model: Option<&Path>, aircraft: bool) -> Result<Vec<u8>> {
    let mut cmd = cargo();
    cmd.args(["rustc", "--profile", "dist", "-p", "hialpha-fmu", "--lib"])
        .args(["--crate-type", "cdylib", "--target", p.triple]);
    if aircraft {
        cmd.args(["--features", "aircraft"]);
    }
    if let Some((var, prog)) = p.linker {
        cmd.env(var, prog);
    }
    cmd.current_dir(workspace_root());
    match model {
        Some(m) => cmd.env(MODEL_ENV, m),
        None => cmd.env_remove(MODEL_ENV),
    };
    let st = cmd.status().context("running cargo rustc")?;
    if !st.success() {
        bail!("cargo build of hialpha-fmu for {} failed", p.triple);
    }
    let file = target_dir()?.join(p.triple).join("dist").join(p.cargo_file);
    std::fs::read(&file).with_context(|| format!("reading {}", file.display()))
}

/// Build `hialpha-fmu-tool` (release, host), which prints the XML and the documentation.
fn build_tool(model: Option<&Path>) -> Result<PathBuf> {
    let mut cmd = cargo();
    cmd.args([
        "build",
        "--release",
        "-p",
        "hialpha-fmu",
        "--bin",
        "hialpha-fmu-tool",
    ])
    .current_dir(workspace_root());
    match model {
        Some(m) => cmd.env(MODEL_ENV, m),
        None => cmd.env_remove(MODEL_ENV),
    };
    if !cmd.status().context("running cargo build")?.success() {
        bail!("cargo build of hialpha-fmu-tool failed");
    }
    Ok(target_dir()?.join("release").join("hialpha-fmu-tool"))
}

fn tool_output(tool: &Path, args: &[&str]) -> Result<String> {
    let out = Command::new(tool)
        .args(args)
        .output()
        .with_context(|| format!("running {}", tool.display()))?;
    if !out.status.success() {
        bail!(
            "{} {:?} failed: {}",
            tool.display(),
            args,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    String::from_utf8(out.stdout).context("tool output is not UTF-8")
}

/// Write `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().context("path has no parent")?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("out")
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// A zip archive of `files` (name, content), deterministic (fixed timestamps, given order).
fn zip_bytes(files: &[(&str, &[u8])]) -> Result<Vec<u8>> {
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in files {
        w.start_file(*name, opts)
            .with_context(|| format!("zip entry {name}"))?;
        w.write_all(data)?;
    }
    Ok(w.finish()?.into_inner())
}

/// One plant's FMUs: its libraries for each platform, its XML and its documentation.
struct PlantFmus<'a> {
    id: &'static str,
    libs: &'a [(&'a Platform, Vec<u8>)],
    xml2: &'a str,
    xml3: &'a str,
    doc: &'a str,
}

impl PlantFmus<'_> {
    /// Write `ID.fmu` (FMI 2.0: the x86-64 Linux and Windows binaries), `ID-fmi3.fmu` (FMI 3.0:
    /// every platform) and, when built, `ID-aarch64.fmu` (FMI 2.0, aarch64 Linux in
    /// `linux64`); returns their paths.
    fn write(&self, out_dir: &Path) -> Result<Vec<PathBuf>> {
        let bin = |dir: &str, p: &Platform| format!("binaries/{dir}/{}.{}", self.id, p.ext);
        let doc = ("documentation/index.html".to_owned(), self.doc.as_bytes());
        let mut fmi2 = vec![("modelDescription.xml".to_owned(), self.xml2.as_bytes())];
        let mut fmi3 = vec![("modelDescription.xml".to_owned(), self.xml3.as_bytes())];
        let mut own = Vec::new();
        for (p, lib) in self.libs {
            match p.fmi2_fmu {
                Some(suffix) => own.push((
                    format!("{}-{suffix}.fmu", self.id),
                    vec![
                        ("modelDescription.xml".to_owned(), self.xml2.as_bytes()),
                        (bin(p.fmi2, p), lib.as_slice()),
                    ],
                )),
                None => fmi2.push((bin(p.fmi2, p), lib.as_slice())),
            }
            fmi3.push((bin(p.fmi3, p), lib.as_slice()));
        }
        let mut fmus = vec![(format!("{}.fmu", self.id), fmi2)];
        fmus.push((format!("{}-fmi3.fmu", self.id), fmi3));
        fmus.extend(own);
        let mut paths = Vec::new();
        for (name, mut files) in fmus {
            files.push(doc.clone());
            let entries: Vec<(&str, &[u8])> = files.iter().map(|(n, d)| (n.as_str(), *d)).collect();
            let path = out_dir.join(name);
            write_atomic(&path, &zip_bytes(&entries)?)?;
            paths.push(path);
        }
        Ok(paths)
    }
}

/// `cargo xtask fmu [--model PATH] [--out DIR] [--host-only]`.
pub fn build_fmus(args: &[String]) -> Result<()> {
    if !(cfg!(target_os = "linux") && cfg!(target_arch = "x86_64")) {
        bail!("the FMUs are built on x86_64 Linux (and cross-built from there)");
    }
    let mut model: Option<PathBuf> = None;
    let mut out_dir: Option<PathBuf> = None;
    let mut host_only = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--model" => model = Some(PathBuf::from(it.next().context("--model needs a path")?)),
            "--out" => out_dir = Some(PathBuf::from(it.next().context("--out needs a directory")?)),
            "--host-only" => host_only = true,
            _ => bail!(
                "unknown argument {a}; usage: cargo xtask fmu [--model PATH/model.rs] [--out DIR] [--host-only]"
            ),
        }
    }
    let model = match model {
        Some(m) => {
            let m = std::fs::canonicalize(&m)
                .with_context(|| format!("--model {}: no such file", m.display()))?;
            if !m.is_file() {
                bail!("--model {}: not a file", m.display());
            }
            Some(m)
        }
        None => None,
    };
    let platforms: &[&Platform] = if host_only {
        &PLATFORMS[..1]
    } else {
        &PLATFORMS
    };
    for p in platforms {
        check_platform(p)?;
    }
    let tool = build_tool(model.as_deref())?;
    let xml2 = tool_output(&tool, &["model-description", "fmi2"])?;
    let xml3 = tool_output(&tool, &["model-description", "fmi3"])?;
    let axml2 = tool_output(&tool, &["model-description", "fmi2", "aircraft"])?;
    let axml3 = tool_output(&tool, &["model-description", "fmi3", "aircraft"])?;
    let doc = tool_output(&tool, &["documentation", "aero"])?;
    let adoc = tool_output(&tool, &["documentation", "aircraft"])?;
    if model.is_none() {
        for (rel, xml) in [
            ("modelDescription/fmi2/modelDescription.xml", &xml2),
            ("modelDescription/fmi3/modelDescription.xml", &xml3),
            (
                "modelDescription/aircraft/fmi2/modelDescription.xml",
                &axml2,
            ),
            (
                "modelDescription/aircraft/fmi3/modelDescription.xml",
                &axml3,
            ),
        ] {
            let committed = std::fs::read_to_string(workspace_root().join(rel)).unwrap_or_default();
            if &committed != xml {
                eprintln!("xtask: warning: {rel} differs from what the code generates; run `cargo xtask model-description`");
            }
        }
    }
    let mut libs = Vec::new();
    for p in platforms {
        libs.push((*p, build_library(p, model.as_deref(), false)?));
    }
    let out_dir = match out_dir {
        Some(d) => d,
        None => target_dir()?.join("fmu"),
    };
    let aero = PlantFmus {
        id: "hialpha_aero",
        libs: &libs,
        xml2: &xml2,
        xml3: &xml3,
        doc: &doc,
    };
    let mut written = aero.write(&out_dir)?;
    // The aircraft: the same crate with the aircraft plant exported. A user model does not
    // change it (it has no aerodynamic model set), so it is built only by default.
    if model.is_none() {
        let mut alibs = Vec::new();
        for p in platforms {
            alibs.push((*p, build_library(p, None, true)?));
        }
        let aircraft = PlantFmus {
            id: "hialpha_aircraft",
            libs: &alibs,
            xml2: &axml2,
            xml3: &axml3,
            doc: &adoc,
        };
        written.extend(aircraft.write(&out_dir)?);
    }
    for p in written {
        println!("{}", p.display());
    }
    Ok(())
}

/// `cargo xtask model-description [--check]`: write (or compare) the committed XML files.
pub fn model_description(args: &[String]) -> Result<()> {
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => bail!("usage: cargo xtask model-description [--check]"),
    };
    let mut cmd = cargo();
    cmd.args(["build", "-p", "hialpha-fmu", "--bin", "hialpha-fmu-tool"])
        .current_dir(workspace_root())
        .env_remove(MODEL_ENV);
    if !cmd.status().context("running cargo build")?.success() {
        bail!("cargo build of hialpha-fmu-tool failed");
    }
    let tool = target_dir()?.join("debug").join("hialpha-fmu-tool");
    let mut stale = Vec::new();
    for (rel, v, plant) in [
        ("modelDescription/fmi2/modelDescription.xml", "fmi2", "aero"),
        ("modelDescription/fmi3/modelDescription.xml", "fmi3", "aero"),
        (
            "modelDescription/aircraft/fmi2/modelDescription.xml",
            "fmi2",
            "aircraft",
        ),
        (
            "modelDescription/aircraft/fmi3/modelDescription.xml",
            "fmi3",
            "aircraft",
        ),
    ] {
        let xml = tool_output(&tool, &["model-description", v, plant])?;
        let path = workspace_root().join(rel);
        let current = std::fs::read_to_string(&path).unwrap_or_default();
        if current == xml {
            continue;
        }
        if check {
            stale.push(rel);
        } else {
            write_atomic(&path, xml.as_bytes())?;
            println!("wrote {rel}");
        }
    }
    if !stale.is_empty() {
        bail!(
            "{} differ from the generated XML; run `cargo xtask model-description`",
            stale.join(", ")
        );
    }
    Ok(())
}
