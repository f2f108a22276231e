//! Property tests: no bytes in a run file or campaign.toml make the reader panic; every
//! rejection names the file.

use hialpha_train::campaign::read_campaign;
use proptest::prelude::*;

const TOML: &str = "format = \"campaign/1\"\nname = \"f\"\nreference_length_m = 1\ncoefficients = [\"cm\"]\n\n[[runs]]\nid = \"a\"\nfile = \"a.csv\"\nkind = \"free\"\nairspeed_m_s = 20\n";

fn csv_like() -> impl Strategy<Value = Vec<u8>> {
    let token = prop_oneof![
        Just(b"t_s".to_vec()),
        Just(b"alpha_deg".to_vec()),
        Just(b"cm".to_vec()),
        Just(b"q_deg_s".to_vec()),
        Just(b"airspeed_m_s".to_vec()),
        Just(b"canard_deg".to_vec()),
        Just(b",".to_vec()),
        Just(b"\n".to_vec()),
        Just(b"\r\n".to_vec()),
        Just(b"#".to_vec()),
        // spreadsheet-export forms: quotes, doubled quotes, a byte order mark
        Just(b"\"".to_vec()),
        Just(b"\"\"".to_vec()),
        Just("\u{feff}".as_bytes().to_vec()),
        Just(b"nan".to_vec()),
        Just(b"-1e308".to_vec()),
        Just(b"1e999".to_vec()),
        Just(b"0.5".to_vec()),
        Just(b"1".to_vec()),
        Just(b"".to_vec()),
        any::<u8>().prop_map(|b| vec![b]),
    ];
    prop::collection::vec(token, 0..80).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_csv_bytes_never_panic(bytes in prop_oneof![csv_like(), prop::collection::vec(any::<u8>(), 0..300)]) {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("campaign.toml"), TOML).unwrap();
        std::fs::write(d.path().join("a.csv"), &bytes).unwrap();
        match read_campaign(d.path()) {
            Ok(c) => {
                let r = &c.runs[0].data;
                prop_assert!(!r.is_empty());
                prop_assert_eq!(r.q_deg_s.len(), r.len());
                prop_assert!(r.alpha_deg.iter().all(|x| x.is_finite()));
            }
            Err(e) => prop_assert!(e.to_string().contains("a.csv") || e.to_string().contains("campaign.toml")),
        }
    }

    #[test]
    fn arbitrary_toml_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300), prefix in 0usize..TOML.len()) {
        let d = tempfile::tempdir().unwrap();
        let mut t = TOML.as_bytes()[..prefix].to_vec();
        t.extend_from_slice(&bytes);
        std::fs::write(d.path().join("campaign.toml"), &t).unwrap();
        std::fs::write(d.path().join("a.csv"), "t_s,alpha_deg,cm\n0,1,2\n").unwrap();
        if let Err(e) = read_campaign(d.path()) {
            prop_assert!(e.to_string().contains("campaign.toml") || e.to_string().contains("a.csv"));
        }
    }
}
