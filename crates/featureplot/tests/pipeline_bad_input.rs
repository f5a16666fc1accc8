//! The pipeline refuses settings it cannot use with a typed error naming the value.

use featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use featureplot::{BearingKinematics, FeatureError};

#[test]
fn bad_slip_speed_and_signal_are_typed_errors() {
    let x: Vec<f64> = (0..4096).map(|i| (i as f64 * 0.37).sin()).collect();
    let b = BearingKinematics::skf_6205();
    let mut d = BearingDiagnosis::new(b, ShaftSpeed::nominal(30.0));
    for slip in [f64::NAN, -0.1, 0.5] {
        d.slip = slip;
        assert!(matches!(
            d.run(&x, 12_000.0),
            Err(FeatureError::InvalidSetting { name: "slip", .. })
        ));
    }
    let d = BearingDiagnosis::new(b, ShaftSpeed::nominal(-30.0));
    assert!(matches!(
        d.run(&x, 12_000.0),
        Err(FeatureError::InvalidSetting { .. })
    ));
    let d = BearingDiagnosis::new(b, ShaftSpeed::nominal(30.0));
    assert!(matches!(
        d.run(&x[..100], 12_000.0),
        Err(FeatureError::SignalTooShort { len: 100, min: 256 })
    ));
    assert!(matches!(
        d.run(&vec![1.0; 4096], 12_000.0),
        Err(FeatureError::InvalidSetting { .. })
    ));
}
