//! `read_campaign`: campaign.toml plus every run's CSV, validated, into a [`Campaign`].

use super::aircraft::{resolve, AircraftSpec};
use super::csv::{parse_run_csv, FlightNeeds};
use super::manifest::parse_manifest;
use super::{Campaign, CampaignError, Run, RunKind};
use rayon::prelude::*;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Reads and validates the campaign in folder `dir` (campaign/1, see docs/campaign-format.md).
///
/// Rejects bad input with an error naming the file and the line and column (CSV) or the key
/// (campaign.toml). Reads only; nothing is written. Run files are parsed in parallel; when
/// several are bad, the error of the first bad run in campaign order is returned.
///
/// A campaign that names an `aircraft` is read with its flight records validated as such
/// (docs/campaign-format.md, "Flight records"); the analyses that fit coefficients read it
/// through this function, so every coefficient column is required there too. Flight records
/// without coefficient columns are read by [`read_flight_campaign`].
pub fn read_campaign(dir: &Path) -> Result<Campaign, CampaignError> {
    read_impl(dir, true).map(|(c, _)| c)
}

/// A flight-record campaign and its aircraft: as [`read_campaign`], but the coefficient columns
/// of flight records are optional (they are what the reconstruction derives), and the campaign
/// must name an aircraft (an error naming the `aircraft` key otherwise).
pub fn read_flight_campaign(dir: &Path) -> Result<(Campaign, AircraftSpec), CampaignError> {
    let (c, a) = read_impl(dir, false)?;
    match a {
        Some(a) => Ok((c, a)),
        None => Err(CampaignError::Key {
            file: c.root.join("campaign.toml"),
            key: "aircraft".into(),
            message: "required key is missing: a flight-record campaign names its aircraft \
                      (\"generic_fighter\" or a file in the campaign folder)"
                .into(),
        }),
    }
}

fn read_impl(
    dir: &Path,
    require_coefficients: bool,
) -> Result<(Campaign, Option<AircraftSpec>), CampaignError> {
    let root = dir.canonicalize().map_err(|e| CampaignError::Io {
        file: dir.to_path_buf(),
        what: "cannot open the campaign folder".into(),
        source: e,
    })?;
    let toml_path = root.join("campaign.toml");
    let toml_bytes = std::fs::read(&toml_path).map_err(|e| CampaignError::Io {
        file: toml_path.clone(),
        what: "cannot read".into(),
        source: e,
    })?;
    let toml_text = utf8(&toml_path, &toml_bytes)?;
    let manifest = parse_manifest(&toml_path, toml_text)?;
    let aircraft = match &manifest.aircraft {
        Some(k) => Some(resolve(&root, &toml_path, k)?),
        None => None,
    };
    if let Some(a) = &aircraft {
        // One reference length for the pitching moment: the aircraft's mean chord.
        let rel = (manifest.reference_length_m - a.mean_chord_m).abs();
        if rel > 1e-9 * a.mean_chord_m.max(1.0) {
            return Err(CampaignError::Key {
                file: toml_path.clone(),
                key: "reference_length_m".into(),
                message: format!(
                    "{} m is not the mean chord of aircraft {:?} ({} m)",
                    manifest.reference_length_m, a.key, a.mean_chord_m
                ),
            });
        }
    }
    let needs = aircraft.as_ref().map(|a| FlightNeeds {
        controls: a.controls.clone(),
        thrust_column: a.thrust == super::ThrustSource::Column,
        require_coefficients,
    });

    // Resolve every file before reading any: a missing or escaping file is a manifest error.
    let mut paths: Vec<PathBuf> = Vec::with_capacity(manifest.runs.len());
    for plan in &manifest.runs {
        let key = format!("{}.file", plan.key);
        let key_err = |message: String| CampaignError::Key {
            file: toml_path.clone(),
            key: key.clone(),
            message,
        };
        let joined = root.join(&plan.file);
        let canon = joined.canonicalize().map_err(|e| {
            key_err(format!(
                "file {:?} does not exist or cannot be opened ({e})",
                plan.file
            ))
        })?;
        if !canon.starts_with(&root) {
            return Err(key_err(format!(
                "file {:?} is outside the campaign folder {}",
                plan.file,
                root.display()
            )));
        }
        if !canon.is_file() {
            return Err(key_err(format!("{:?} is not a regular file", plan.file)));
        }
        paths.push(canon);
    }

    let parsed: Vec<Result<(Vec<u8>, Run), CampaignError>> = manifest
        .runs
        .par_iter()
        .zip(paths.par_iter())
        .map(|(plan, path)| {
            let bytes = std::fs::read(path).map_err(|e| CampaignError::Io {
                file: path.clone(),
                what: "cannot read".into(),
                source: e,
            })?;
            let text = utf8(path, &bytes)?;
            let flight = needs.as_ref().filter(|_| plan.kind == RunKind::Free);
            let data = parse_run_csv(path, text, plan, &manifest.coefficients, flight)?;
            let run = Run {
                id: plan.id.clone(),
                file: plan.file.clone(),
                kind: plan.kind,
                airspeed_m_s: plan.airspeed_m_s,
                mean_deg: plan.mean_deg,
                amplitude_deg: plan.amplitude_deg,
                frequency_hz: plan.frequency_hz,
                conditions: plan.conditions.clone(),
                data,
            };
            Ok((bytes, run))
        })
        .collect();

    let mut hasher = Sha256::new();
    hash_part(&mut hasher, "campaign.toml", &toml_bytes);
    let mut runs = Vec::with_capacity(parsed.len());
    for r in parsed {
        let (bytes, run) = r?;
        hash_part(&mut hasher, &run.file.to_string_lossy(), &bytes);
        runs.push(run);
    }
    let data_hash = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect::<String>();
    let campaign = Campaign {
        name: manifest.name,
        description: manifest.description,
        reference_length_m: manifest.reference_length_m,
        coefficients: manifest.coefficients,
        runs,
        root,
        data_hash,
    };
    Ok((campaign, aircraft))
}

/// The data hash covers, in order, campaign.toml and each run's file: for each part its name
/// (as written in campaign.toml), a NUL byte, its length as 8 little-endian bytes, its bytes.
fn hash_part(h: &mut Sha256, name: &str, bytes: &[u8]) {
    h.update(name.as_bytes());
    h.update([0u8]);
    h.update((bytes.len() as u64).to_le_bytes());
    h.update(bytes);
}

/// The file as UTF-8 text, or an error naming the line of the first bad byte.
fn utf8<'a>(file: &Path, bytes: &'a [u8]) -> Result<&'a str, CampaignError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let ok = &bytes[..e.valid_up_to()];
        let line = 1 + ok.iter().filter(|&&b| b == b'\n').count();
        CampaignError::Line {
            file: file.to_path_buf(),
            line,
            message: "the file is not valid UTF-8 text".into(),
        }
    })
}
