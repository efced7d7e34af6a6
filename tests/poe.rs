//! Product of exponentials: every bundled robot converted to PoE form (its
//! home pose `M` and screw axes) has the engine's forward kinematics and
//! Jacobians (1e-12); the PoE table read back is the same robot for the
//! engine and for `robot!` (dynamics included); bad tables are clear errors.

use articulate::robots::models;
use articulate::runtime::algorithms::{crba, forward_kinematics, frame_jacobian, rnea};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::model::poe::{self, PoeTable, ScrewFrame};
use articulate::runtime::screw::{adjoint, Poe};
use articulate::runtime::{GenericRobot, Model, Robot};
use nalgebra::SMatrix;

const TOL: f64 = 1e-12;

fn random_q<const N: usize>(rng: &mut Xorshift64) -> [f64; N] {
    core::array::from_fn(|_| rng.range(-3.0, 3.0))
}

/// The PoE chain of `model` against the engine on 100 random configurations.
fn same_kinematics<const N: usize>(name: &str, model: &Model) {
    let chain = Poe::<N>::from_model(model).unwrap();
    let mut data = model.data();
    let mut rng = Xorshift64::new(7);
    for _ in 0..100 {
        let q: [f64; N] = random_q(&mut rng);
        let pose = forward_kinematics(model, &mut data, &q).unwrap()[model.tip];
        let t = chain.fk(&q);
        let error = (t.rot - pose.rot).amax().max((t.trans - pose.trans).amax());
        assert!(error < TOL, "{name}: PoE FK off by {error:e}");
        let tb = chain.fk_body(&q);
        assert!((tb.rot - t.rot).amax().max((tb.trans - t.trans).amax()) < TOL, "{name}: body form");
        let j = frame_jacobian(model, &mut data, &q, model.tip).unwrap();
        let jg = chain.geometric_jacobian(&q);
        let error = SMatrix::<f64, 6, N>::from_fn(|r, c| jg[(r, c)] - j[(r, c)]).amax();
        assert!(error < TOL, "{name}: Jacobian off by {error:e}");
        // J_b = Ad_{T⁻¹} J_s
        let relation = (chain.body_jacobian(&q) - adjoint(&t.inverse()) * chain.space_jacobian(&q)).amax();
        assert!(relation < TOL, "{name}: J_b − Ad_T⁻¹ J_s = {relation:e}");
    }
}

#[test]
fn every_bundled_robot_in_poe_form_has_the_engines_kinematics() {
    same_kinematics::<7>("panda", &models::panda());
    same_kinematics::<6>("ur5", &models::ur5());
    same_kinematics::<7>("iiwa", &models::iiwa());
    same_kinematics::<6>("puma560", &models::puma560());
    same_kinematics::<2>("planar2r", &models::planar2r());
    same_kinematics::<3>("planar3r", &models::planar3r());
    same_kinematics::<7>("panda_mdh", &models::panda_mdh());
}

/// `model` written as a PoE table and read back: the same FK, Jacobian, M and
/// RNEA on 50 random states.
fn same_robot<const N: usize>(name: &str, model: &Model) {
    let text = PoeTable::from_model(model).unwrap().to_toml();
    let back = poe::load_str(&text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    let (mut a, mut b) = (model.data(), back.data());
    let mut rng = Xorshift64::new(11);
    for _ in 0..50 {
        let (q, qd, qdd): ([f64; N], [f64; N], [f64; N]) = (random_q(&mut rng), random_q(&mut rng), random_q(&mut rng));
        let (x, y) = (
            forward_kinematics(model, &mut a, &q).unwrap()[model.tip],
            forward_kinematics(&back, &mut b, &q).unwrap()[back.tip],
        );
        assert!((x.rot - y.rot).amax().max((x.trans - y.trans).amax()) < TOL, "{name}: FK");
        let scale = |m: &nalgebra::DMatrix<f64>| m.amax().max(1.0);
        let (ma, mb) = (crba(model, &mut a, &q).unwrap().clone(), crba(&back, &mut b, &q).unwrap().clone());
        assert!((&ma - &mb).amax() < TOL * scale(&ma), "{name}: M off by {:e}", (&ma - &mb).amax());
        let (ta, tb) =
            (rnea(model, &mut a, &q, &qd, &qdd).unwrap().clone(), rnea(&back, &mut b, &q, &qd, &qdd).unwrap().clone());
        assert!((&ta - &tb).amax() < TOL * ta.amax().max(1.0), "{name}: RNEA off by {:e}", (&ta - &tb).amax());
    }
}

#[test]
fn a_poe_table_read_back_is_the_same_robot() {
    same_robot::<7>("panda", &models::panda());
    same_robot::<6>("ur5", &models::ur5());
    same_robot::<7>("iiwa", &models::iiwa());
    same_robot::<6>("puma560", &models::puma560());
    same_robot::<2>("planar2r", &models::planar2r());
}

#[test]
fn body_frame_screws_describe_the_same_chain() {
    let mut table = PoeTable::from_model(&models::ur5()).unwrap();
    let space = Poe::<6>::from_table(&table).unwrap();
    let body = space.body_screws();
    for (j, b) in table.joints.iter_mut().zip(&body) {
        j.screw = core::array::from_fn(|k| b[k]);
    }
    table.frame = ScrewFrame::Body;
    let from_body = Poe::<6>::from_table(&table).unwrap();
    let model = table.build().unwrap();
    let mut data = model.data();
    let q = [0.3, -1.2, 0.8, 0.1, -0.7, 2.0];
    let (a, b) = (space.fk(&q), from_body.fk(&q));
    assert!((a.trans - b.trans).amax() < TOL && (a.rot - b.rot).amax() < TOL);
    let x = forward_kinematics(&model, &mut data, &q).unwrap()[model.tip];
    assert!((a.trans - x.trans).amax() < TOL && (a.rot - x.rot).amax() < TOL, "the body-frame table's model");
}

articulate::robot!(Ur5Poe, poe = "robots/descriptions/ur5_poe.toml");

/// `robot!` compiles the bundled `ur5_poe.toml` (written by `articulate poe`
/// from the URDF): the same tip pose, Jacobian, mass matrix and RNEA as the
/// engine on the table as written, to 1e-12 plus 100 times the largest axis
/// change snapping made (wrist_2's axis' 9.8e-12 component, the URDF's
/// `1.57079632679` seen from the space frame, become 0).
#[test]
fn robot_compiles_a_poe_table() {
    let path = "robots/descriptions/ur5_poe.toml";
    let written = GenericRobot::<6>::new(Model::from_poe_file(path).unwrap()).unwrap();
    let compiled =
        poe::read_file(path.as_ref()).unwrap().snap(articulate::runtime::model::SNAP_TOLERANCE).build().unwrap();
    assert_eq!(compiled.snapping.snapped, 1, "wrist_2's axis");
    let tol = TOL + 100.0 * compiled.snapping.largest;
    let mut rng = Xorshift64::new(3);
    for _ in 0..50 {
        let (q, qd, qdd): ([f64; 6], [f64; 6], [f64; 6]) = (random_q(&mut rng), random_q(&mut rng), random_q(&mut rng));
        let (a, b) = (Ur5Poe.fk(&q), written.fk(&q));
        assert!((a.trans - b.trans).amax() < tol && (a.rot - b.rot).amax() < tol);
        assert!((Ur5Poe.jacobian(&q) - written.jacobian(&q)).amax() < tol);
        let m = written.mass_matrix(&q);
        assert!((Ur5Poe.mass_matrix(&q) - m).amax() < tol * m.amax());
        let tau = written.rnea(&q, &qd, &qdd);
        assert!((Ur5Poe.rnea(&q, &qd, &qdd) - tau).amax() < tol * tau.amax().max(1.0));
    }
}

fn table_error(edit: impl Fn(&mut PoeTable)) -> String {
    let mut table = PoeTable::from_model(&models::planar2r()).unwrap();
    edit(&mut table);
    table.build().unwrap_err().to_string()
}

#[test]
fn bad_tables_are_clear_errors() {
    let e = table_error(|t| t.joints[0].screw[2] = 1.1);
    assert!(e.starts_with("joint `joint1`: a revolute screw needs a unit ω, not |ω| = 1.1"), "{e}");
    let e = table_error(|t| t.joints[1].screw[5] = 0.3);
    assert!(e.contains("joint `joint2`: the screw has pitch") && e.contains("helical"), "{e}");
    let e = table_error(|t| t.home[(0, 0)] = 0.9);
    assert!(e.starts_with("`M` is not a rigid transform"), "{e}");
    let e = table_error(|t| t.home[(3, 1)] = 0.1);
    assert!(e.starts_with("`M` is not a rigid transform"), "{e}");
    let e = table_error(|t| {
        t.joints[0].kind = articulate::runtime::model::JointKind::Prismatic;
    });
    assert!(e.starts_with("joint `joint1`: a prismatic screw needs ω = 0 and a unit v"), "{e}");
    let e = table_error(|t| t.joints[0].qlim = None);
    assert!(e.contains("`qlim` is required"), "{e}");
    let e = table_error(|t| t.joints[0].screw[0] = f64::NAN);
    assert!(e.contains("not a finite number"), "{e}");
    // a tree is not a chain: the Panda URDF's fingers, unlocked
    let tree = articulate::runtime::model::urdf::load_str(
        articulate::robots::descriptions::PANDA_URDF,
        &articulate::runtime::model::urdf::UrdfOptions::default(),
    )
    .unwrap();
    let e = PoeTable::from_model(&tree).unwrap_err().to_string();
    assert!(e.contains("is not on the chain from the base to the tip"), "{e}");
    let e = poe::load_str("name = \"x\"\nM = 3").unwrap_err().to_string();
    assert!(e.starts_with("invalid PoE table"), "{e}");
}
