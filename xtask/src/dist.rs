//! `cargo xtask dist PREFIX`: the C library installed as C and C++ projects find it.
//!
//! Builds hialpha-ffi in the `dist` profile (fat LTO; see the workspace Cargo.toml) and writes
//! - `PREFIX/include/hialpha.h` (the committed cbindgen header),
//! - `PREFIX/lib/libhialpha.a` (static, debug info stripped; link it with `-lpthread -ldl -lm`),
//! - `PREFIX/lib/libhialpha.so.VERSION` with the soname `libhialpha.so.MAJOR` and the links
//!   `libhialpha.so.MAJOR`, `libhialpha.so`,
//! - `PREFIX/lib/pkgconfig/hialpha.pc` (relocatable: its prefix is `${pcfiledir}/../..`),
//! - `PREFIX/lib/cmake/hialpha/hialphaConfig.cmake` and `hialphaConfigVersion.cmake`: the
//!   imported targets `hialpha::hialpha` (shared) and `hialpha::hialpha_static`.
//!
//! The prefix tree is relocatable: both the pkg-config file and the CMake package locate the
//! library relative to themselves.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::fmu::{cargo, target_dir, workspace_root, write_atomic};

const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The major version of the soname: 0.x releases may break the ABI at each minor version.
fn soname_version() -> String {
    let mut parts = VERSION.split('.');
    let major = parts.next().unwrap_or("0");
    let minor = parts.next().unwrap_or("0");
    if major == "0" {
        format!("0.{minor}")
    } else {
        major.to_owned()
    }
}

/// Build hialpha-ffi as `crate_type` in the dist profile; returns the file cargo wrote.
fn build(crate_type: &str, extra: &[&str]) -> Result<PathBuf> {
    let mut cmd = cargo();
    cmd.args(["rustc", "--profile", "dist", "-p", "hialpha-ffi", "--lib"])
        .args(["--crate-type", crate_type])
        .current_dir(workspace_root());
    if !extra.is_empty() {
        cmd.arg("--").args(extra);
    }
    if !cmd.status().context("running cargo rustc")?.success() {
        bail!("cargo build of hialpha-ffi ({crate_type}) failed");
    }
    let file = if crate_type == "staticlib" {
        "libhialpha_ffi.a"
    } else {
        "libhialpha_ffi.so"
    };
    Ok(target_dir()?.join("dist").join(file))
}

fn pkg_config() -> String {
    format!(
        "prefix=${{pcfiledir}}/../..\n\
         includedir=${{prefix}}/include\n\
         libdir=${{prefix}}/lib\n\
         \n\
         Name: hialpha\n\
         Description: C ABI of hialpha-core: unsteady aerodynamic models at high angles of attack and a 6-DOF aircraft\n\
         Version: {VERSION}\n\
         Cflags: -I${{includedir}}\n\
         Libs: -L${{libdir}} -lhialpha\n\
         Libs.private: -lpthread -ldl -lm\n"
    )
}

fn cmake_config(so: &str) -> String {
    format!(
        r#"# hialpha {VERSION}: the C ABI of hialpha-core (written by `cargo xtask dist`).
#   find_package(hialpha REQUIRED)
#   target_link_libraries(app PRIVATE hialpha::hialpha)          # shared library
#   target_link_libraries(app PRIVATE hialpha::hialpha_static)   # static library
# Relocatable: the prefix is found from this file's location (PREFIX/lib/cmake/hialpha).
get_filename_component(_hialpha_prefix "${{CMAKE_CURRENT_LIST_DIR}}/../../.." ABSOLUTE)
set(hialpha_INCLUDE_DIRS "${{_hialpha_prefix}}/include")
if(NOT TARGET hialpha::hialpha)
  add_library(hialpha::hialpha SHARED IMPORTED)
  set_target_properties(hialpha::hialpha PROPERTIES
    IMPORTED_LOCATION "${{_hialpha_prefix}}/lib/{so}"
    IMPORTED_SONAME "{so}"
    INTERFACE_INCLUDE_DIRECTORIES "${{_hialpha_prefix}}/include")
endif()
if(NOT TARGET hialpha::hialpha_static)
  include(CMakeFindDependencyMacro)
  set(THREADS_PREFER_PTHREAD_FLAG ON)
  find_dependency(Threads)
  add_library(hialpha::hialpha_static STATIC IMPORTED)
  set_target_properties(hialpha::hialpha_static PROPERTIES
    IMPORTED_LOCATION "${{_hialpha_prefix}}/lib/libhialpha.a"
    IMPORTED_LINK_INTERFACE_LANGUAGES "C"
    INTERFACE_INCLUDE_DIRECTORIES "${{_hialpha_prefix}}/include"
    INTERFACE_LINK_LIBRARIES "Threads::Threads;${{CMAKE_DL_LIBS}};m")
endif()
set(hialpha_LIBRARIES hialpha::hialpha)
set(hialpha_FOUND TRUE)
unset(_hialpha_prefix)
"#
    )
}

fn cmake_version() -> String {
    format!(
        r#"# hialpha {VERSION}: compatible with requests of the same major version (0.x: same minor).
set(PACKAGE_VERSION "{VERSION}")
string(REPLACE "." ";" _hialpha_have "${{PACKAGE_VERSION}}")
string(REPLACE "." ";" _hialpha_want "${{PACKAGE_FIND_VERSION}}.0.0")
list(GET _hialpha_have 0 _have_major)
list(GET _hialpha_have 1 _have_minor)
list(GET _hialpha_want 0 _want_major)
list(GET _hialpha_want 1 _want_minor)
if(PACKAGE_FIND_VERSION VERSION_GREATER PACKAGE_VERSION OR NOT _have_major EQUAL _want_major
   OR (_have_major EQUAL 0 AND NOT _have_minor EQUAL _want_minor))
  set(PACKAGE_VERSION_COMPATIBLE FALSE)
else()
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
  if(PACKAGE_FIND_VERSION STREQUAL PACKAGE_VERSION)
    set(PACKAGE_VERSION_EXACT TRUE)
  endif()
endif()
if(NOT CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(PACKAGE_VERSION "${{PACKAGE_VERSION}} (64-bit)")
  set(PACKAGE_VERSION_UNSUITABLE TRUE)
endif()
"#
    )
}

fn symlink(target: &str, link: &Path) -> Result<()> {
    if link.symlink_metadata().is_ok() {
        std::fs::remove_file(link).with_context(|| format!("removing {}", link.display()))?;
    }
    std::os::unix::fs::symlink(target, link)
        .with_context(|| format!("linking {} -> {target}", link.display()))
}

/// `cargo xtask dist PREFIX`.
pub fn dist(args: &[String]) -> Result<()> {
    if !cfg!(target_os = "linux") {
        bail!("cargo xtask dist writes a Linux prefix tree");
    }
    let [prefix] = args else {
        bail!("usage: cargo xtask dist PREFIX");
    };
    let prefix = PathBuf::from(prefix);
    let sover = soname_version();
    let soname = format!("libhialpha.so.{sover}");
    let real = format!("libhialpha.so.{VERSION}");
    let static_lib = build("staticlib", &[])?;
    // The archive carries the debug info of the prebuilt standard library (5 of its 8 MB).
    let stripped = static_lib.with_extension("stripped.a");
    let st = std::process::Command::new("strip")
        .arg("--strip-debug")
        .arg("-o")
        .arg(&stripped)
        .arg(&static_lib)
        .status()
        .context("running strip (binutils)")?;
    if !st.success() {
        bail!("strip --strip-debug {} failed", static_lib.display());
    }
    let static_bytes =
        std::fs::read(&stripped).with_context(|| format!("reading {}", stripped.display()))?;
    let soname_arg = format!("link-arg=-Wl,-soname,{soname}");
    let shared = build("cdylib", &["-C", &soname_arg])?;
    let shared_bytes =
        std::fs::read(&shared).with_context(|| format!("reading {}", shared.display()))?;
    let header = std::fs::read(workspace_root().join("ffi/include/hialpha.h"))
        .context("reading ffi/include/hialpha.h")?;

    let lib = prefix.join("lib");
    write_atomic(&prefix.join("include/hialpha.h"), &header)?;
    write_atomic(&lib.join("libhialpha.a"), &static_bytes)?;
    write_atomic(&lib.join(&real), &shared_bytes)?;
    std::fs::set_permissions(lib.join(&real), std::fs::Permissions::from_mode(0o755))?;
    symlink(&real, &lib.join(&soname))?;
    symlink(&soname, &lib.join("libhialpha.so"))?;
    write_atomic(&lib.join("pkgconfig/hialpha.pc"), pkg_config().as_bytes())?;
    let cmake = lib.join("cmake/hialpha");
    write_atomic(
        &cmake.join("hialphaConfig.cmake"),
        cmake_config(&soname).as_bytes(),
    )?;
    write_atomic(
        &cmake.join("hialphaConfigVersion.cmake"),
        cmake_version().as_bytes(),
    )?;
    for rel in [
        "include/hialpha.h",
        "lib/libhialpha.a",
        &format!("lib/{real}"),
        &format!("lib/{soname}"),
        "lib/libhialpha.so",
        "lib/pkgconfig/hialpha.pc",
        "lib/cmake/hialpha/hialphaConfig.cmake",
        "lib/cmake/hialpha/hialphaConfigVersion.cmake",
    ] {
        println!("{}", prefix.join(rel).display());
    }
    Ok(())
}
