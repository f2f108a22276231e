//! The committed modelDescription/ files are exactly what the code generates. When this
//! fails after a change of the variable table or of the default model, run
//! `cargo xtask model-description` and commit the result.

#[test]
#[cfg_attr(
    hialpha_user_model,
    ignore = "built with a user model: the committed XML is the default model's"
)]
fn committed_xml_equals_generated() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (rel, generated) in hialpha_fmu::model_description::committed_files() {
        let committed = std::fs::read_to_string(root.join(rel))
            .unwrap_or_else(|e| panic!("{rel}: {e}; run `cargo xtask model-description`"));
        assert!(
            committed == generated,
            "{rel} differs from the generated XML; run `cargo xtask model-description`"
        );
    }
}

#[test]
fn token_is_a_guid_and_in_both_files() {
    let t = hialpha_fmu::token::TOKEN;
    assert_eq!(t.len(), 38);
    assert!(t.starts_with('{') && t.ends_with('}'));
    assert!(hialpha_fmu::model_description::fmi2().contains(&format!("guid=\"{t}\"")));
    assert!(hialpha_fmu::model_description::fmi3().contains(&format!("instantiationToken=\"{t}\"")));
}

#[test]
fn aircraft_token_is_its_own_and_in_both_files() {
    use hialpha_fmu::aircraft_plant::Plant;
    use hialpha_fmu::model_description::{fmi2_of, fmi3_of};
    let t = hialpha_fmu::token::AIRCRAFT_TOKEN;
    assert_eq!(t.len(), 38);
    assert_ne!(t, hialpha_fmu::token::TOKEN);
    assert!(fmi2_of::<Plant>().contains(&format!("guid=\"{t}\"")));
    assert!(fmi3_of::<Plant>().contains(&format!("instantiationToken=\"{t}\"")));
    assert!(fmi2_of::<Plant>().contains("modelIdentifier=\"hialpha_aircraft\""));
}
