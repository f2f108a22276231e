//! Building the FMUs.
//!
//! `cargo xtask fmu` builds hialpha-fmu in release and writes, under `<target>/fmu/` (the
//! cargo target directory, so CARGO_TARGET_DIR is honoured):
//! - `hialpha_aero.fmu` (FMI 2.0, `binaries/linux64/hialpha_aero.so`),
//! - `hialpha_aero-fmi3.fmu` (FMI 3.0, `binaries/x86_64-linux/hialpha_aero.so`),
//! - `hialpha_aircraft.fmu` and `hialpha_aircraft-fmi3.fmu`, the 6-DOF aircraft (the same
//!   crate built again with the cargo feature `aircraft`; not with `--model`).
//!
//! `--model PATH/model.rs` compiles a user's identified model (the `model.rs` that
//! `hialpha identify` writes) into the FMU instead of the core's default: the build script of
//! hialpha-fmu reads it through `HIALPHA_FMU_MODEL_RS`, and the GUID changes with it.
//! The XML is printed by `hialpha-fmu-tool`, built in the same cargo invocation, so binary and
//! modelDescription.xml always come from the same model.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

const MODEL_ENV: &str = "HIALPHA_FMU_MODEL_RS";

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask has a parent")
        .to_path_buf()
}

/// The cargo target directory as cargo itself resolves it (env, config, default).
fn target_dir() -> Result<PathBuf> {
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

/// Build the cdylib (and, for the aerodynamic FMU, the tool) in release, with `model`
/// compiled in (or the default); `aircraft` selects the aircraft plant (cargo feature).
fn build(model: Option<&Path>, aircraft: bool) -> Result<()> {
    let mut cmd = cargo();
    cmd.args(["build", "--release", "-p", "hialpha-fmu", "--lib"]);
    if aircraft {
        cmd.args(["--features", "aircraft"]);
    } else {
        cmd.args(["--bin", "hialpha-fmu-tool"]);
    }
    cmd.current_dir(workspace_root());
    match model {
        Some(m) => cmd.env(MODEL_ENV, m),
        None => cmd.env_remove(MODEL_ENV),
    };
    let st = cmd.status().context("running cargo build")?;
    if !st.success() {
        bail!("cargo build of hialpha-fmu failed");
    }
    Ok(())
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
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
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

/// `cargo xtask fmu [--model PATH] [--out DIR]`.
pub fn build_fmus(args: &[String]) -> Result<()> {
    if !(cfg!(target_os = "linux") && cfg!(target_arch = "x86_64")) {
        bail!(
            "the FMUs are packaged for x86_64 Linux only (binaries/linux64, binaries/x86_64-linux)"
        );
    }
    let mut model: Option<PathBuf> = None;
    let mut out_dir: Option<PathBuf> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--model" => model = Some(PathBuf::from(it.next().context("--model needs a path")?)),
            "--out" => out_dir = Some(PathBuf::from(it.next().context("--out needs a directory")?)),
            _ => bail!(
                "unknown argument {a}; usage: cargo xtask fmu [--model PATH/model.rs] [--out DIR]"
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
    build(model.as_deref(), false)?;
    let target = target_dir()?;
    let release = target.join("release");
    let so = std::fs::read(release.join("libhialpha_fmu.so"))
        .context("reading the built libhialpha_fmu.so")?;
    let tool = release.join("hialpha-fmu-tool");
    let xml2 = tool_output(&tool, &["model-description", "fmi2"])?;
    let xml3 = tool_output(&tool, &["model-description", "fmi3"])?;
    let axml2 = tool_output(&tool, &["model-description", "fmi2", "aircraft"])?;
    let axml3 = tool_output(&tool, &["model-description", "fmi3", "aircraft"])?;
    // The aircraft binary: the same crate with the aircraft plant exported. A user model
    // does not change it (it has no aerodynamic model set), so it is built only by default.
    let aircraft_so = if model.is_none() {
        build(None, true)?;
        Some(
            std::fs::read(release.join("libhialpha_fmu.so"))
                .context("reading the built libhialpha_fmu.so (aircraft)")?,
        )
    } else {
        None
    };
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
    let out_dir = out_dir.unwrap_or_else(|| target.join("fmu"));
    let fmu2 = out_dir.join("hialpha_aero.fmu");
    let fmu3 = out_dir.join("hialpha_aero-fmi3.fmu");
    write_atomic(
        &fmu2,
        &zip_bytes(&[
            ("modelDescription.xml", xml2.as_bytes()),
            ("binaries/linux64/hialpha_aero.so", &so),
        ])?,
    )?;
    write_atomic(
        &fmu3,
        &zip_bytes(&[
            ("modelDescription.xml", xml3.as_bytes()),
            ("binaries/x86_64-linux/hialpha_aero.so", &so),
        ])?,
    )?;
    println!("{}", fmu2.display());
    println!("{}", fmu3.display());
    if let Some(aso) = aircraft_so {
        for (name, xml, dir) in [
            ("hialpha_aircraft.fmu", &axml2, "linux64"),
            ("hialpha_aircraft-fmi3.fmu", &axml3, "x86_64-linux"),
        ] {
            let path = out_dir.join(name);
            let bin = format!("binaries/{dir}/hialpha_aircraft.so");
            write_atomic(
                &path,
                &zip_bytes(&[("modelDescription.xml", xml.as_bytes()), (&bin, &aso)])?,
            )?;
            println!("{}", path.display());
        }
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
