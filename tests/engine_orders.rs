//! Engine-order excitation: firing frequencies from the engine, responses from the unit-torque FRF.

use crate::common;

use rollaxis::analysis::engine_orders::{Engine, EngineError, OrderHarmonic, run_up, steady_speed};
use rollaxis::analysis::frf;
use rollaxis::assembly::assemble;

#[test]
fn firing_frequency_follows_cylinders_and_strokes() {
    // A four-stroke cylinder fires every second revolution, a two-stroke one every revolution.
    for (cylinders, strokes, rpm) in [(4, 4, 750.0), (6, 4, 800.0), (3, 2, 1200.0), (1, 4, 3000.0)]
    {
        let Ok(engine) = Engine::new(cylinders, strokes) else {
            panic!("valid engine rejected")
        };
        let revolutions_per_s = rpm / 60.0;
        let fires_per_revolution = f64::from(cylinders) / (f64::from(strokes) / 2.0);
        assert!(
            (engine.firing_frequency_hz(rpm) - revolutions_per_s * fires_per_revolution).abs()
                < 1e-12
        );
    }
}

#[test]
fn order_response_is_the_scaled_unit_torque_response() {
    let a = assemble(&common::table1_like());
    let Ok(engine) = Engine::new(4, 4) else {
        panic!("valid engine rejected")
    };
    let harmonics = [
        OrderHarmonic {
            multiple: 1.0,
            torque_n_m: 40.0,
        },
        OrderHarmonic {
            multiple: 0.5,
            torque_n_m: 5.0,
        },
        OrderHarmonic {
            multiple: 2.0,
            torque_n_m: 12.0,
        },
    ];
    let Ok(idle) = steady_speed(&a, &engine, 750.0, &harmonics) else {
        panic!("valid input rejected")
    };
    for (response, harmonic) in idle.iter().zip(&harmonics) {
        let f = harmonic.multiple * engine.firing_frequency_hz(750.0);
        assert_eq!(response.frequency_hz, f);
        let unit = frf::direct_at(&a, 1.0, vec![f]).q_g1[0];
        assert!(
            (response.q_g1 - unit * nalgebra::Complex::new(harmonic.torque_n_m, 0.0)).norm()
                <= 1e-12 * response.q_g1.norm()
        );
    }
    let Ok(sweep) = run_up(&a, &engine, 800.0, 6000.0, 27, &harmonics) else {
        panic!("valid input rejected")
    };
    assert_eq!(sweep.len(), 27);
    assert_eq!((sweep[0].rpm, sweep[26].rpm), (800.0, 6000.0));
    for point in &sweep {
        for (response, harmonic) in point.orders.iter().zip(&harmonics) {
            let expected = harmonic.multiple * point.rpm / 60.0 * 2.0;
            assert!((response.frequency_hz - expected).abs() < 1e-9);
        }
    }
}

#[test]
fn bad_engine_input_names_the_field() {
    let a = assemble(&common::table1_like());
    assert_eq!(Engine::new(0, 4), Err(EngineError::Cylinders));
    assert_eq!(Engine::new(4, 3), Err(EngineError::Strokes(3)));
    let Ok(engine) = Engine::new(4, 4) else {
        panic!("valid engine rejected")
    };
    let ok = [OrderHarmonic {
        multiple: 1.0,
        torque_n_m: 1.0,
    }];
    assert!(matches!(
        steady_speed(&a, &engine, f64::NAN, &ok),
        Err(EngineError::Rpm(_))
    ));
    assert!(matches!(
        steady_speed(&a, &engine, -750.0, &ok),
        Err(EngineError::Rpm(_))
    ));
    assert_eq!(
        run_up(&a, &engine, 800.0, 900.0, 1, &ok).err(),
        Some(EngineError::Points(1))
    );
    let bad = [
        ok[0],
        OrderHarmonic {
            multiple: 0.0,
            torque_n_m: 1.0,
        },
    ];
    assert_eq!(
        steady_speed(&a, &engine, 750.0, &bad).err(),
        Some(EngineError::Multiple {
            index: 1,
            value: 0.0
        })
    );
    let bad = [OrderHarmonic {
        multiple: 1.0,
        torque_n_m: f64::INFINITY,
    }];
    let Err(e) = steady_speed(&a, &engine, 750.0, &bad) else {
        panic!("infinite torque accepted")
    };
    assert!(e.to_string().starts_with("harmonics[0].torque_n_m"), "{e}");
}

/// The grounded response is the coupled one with the frame made immovable (heavy and held by
/// stiff frame mounts), and it differs from the coupled response on the real frame.
#[test]
fn grounded_order_response_is_the_powertrain_on_an_immovable_frame() {
    let system = common::table1_like();
    let mut immovable = system.clone();
    immovable.frame.mass_kg *= 1e6;
    immovable.frame.inertia_kg_m2 *= 1e6;
    for mount in &mut immovable.frame_mounts {
        mount.element.stiffness_n_per_m *= 1e8;
    }
    let Ok(engine) = Engine::new(6, 4) else {
        panic!("valid engine rejected")
    };
    let harmonics = [0.5, 1.0, 1.5, 2.0].map(|multiple| OrderHarmonic {
        multiple,
        torque_n_m: 30.0,
    });
    let (Ok(real), Ok(held)) = (
        run_up(&assemble(&system), &engine, 600.0, 1400.0, 9, &harmonics),
        run_up(&assemble(&immovable), &engine, 600.0, 1400.0, 9, &harmonics),
    ) else {
        panic!("valid input rejected")
    };
    let mut largest_coupling: f64 = 0.0;
    for (r, h) in real.iter().zip(&held) {
        for (order, on_rigid_frame) in r.orders.iter().zip(&h.orders) {
            let grounded = order.q_g1_grounded;
            assert!((grounded - on_rigid_frame.q_g1).norm() <= 1e-6 * grounded.norm());
            assert!((grounded - on_rigid_frame.q_g1_grounded).norm() <= 1e-12 * grounded.norm());
            largest_coupling =
                largest_coupling.max((order.q_g1 - grounded).norm() / order.q_g1.norm());
        }
    }
    assert!(largest_coupling > 1e-2, "{largest_coupling}");
}
