//! The data screening on the measured campaigns in ../shared/data (read in place): the
//! faults it reports there, column by column.

use hialpha_train::campaign::{read_campaign, Campaign};
use hialpha_train::faults::{screen, FaultKind, Handling};
use std::path::PathBuf;

fn measured(name: &str) -> Campaign {
    let shared = std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data").join(name);
    read_campaign(&dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
}

#[test]
fn print_measured() {
    for name in ["osu-s809", "gu-ahavaw"] {
        let c = measured(name);
        for col in c.coefficients.clone() {
            let s = screen(&c, &[col.clone()], Handling::Weights);
            println!("{name} {col}: {} faults", s.faults.len());
            for f in &s.faults {
                println!("  {} {} {} | {}", f.run, f.kind.as_str(), f.where_, f.action);
            }
            let _ = FaultKind::Noise;
        }
    }
}
