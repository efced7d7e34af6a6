//! Joint order on trees is Pinocchio's (urdfdom's): depth first, the children
//! of a link in the byte-wise order of their joints' names, whatever the
//! order of the file.

use articulate::runtime::algorithms::{crba, forward_kinematics, frame_jacobian, rnea};
use articulate::runtime::model::urdf::{load_file, load_str, UrdfOptions};
use articulate::runtime::Model;

/// A link with some inertia, and a revolute joint `name` from `parent` to
/// `child` about `axis`, at `xyz`.
fn link(name: &str, mass: f64) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="0.01 0.02 0.1"/><mass value="{mass}"/>
        <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial></link>"#
    )
}

fn joint(name: &str, parent: &str, child: &str, axis: &str, xyz: &str) -> String {
    format!(
        r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
        <origin xyz="{xyz}" rpy="0.1 0.2 0.3"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>"#
    )
}

/// A torso with a 3-joint arm on each side; `right_first`: the file lists the
/// right arm (links and joints) before the left one.
fn two_arms(right_first: bool) -> String {
    let arm = |side: &str, y: &str| {
        let mut s = String::new();
        for (k, axis) in ["0 0 1", "0 1 0", "1 0 0"].iter().enumerate() {
            let parent = if k == 0 { "torso".to_string() } else { format!("{side}_link{k}") };
            let xyz = if k == 0 { format!("0 {y} 0.4") } else { "0.05 0 0.3".to_string() };
            s += &link(&format!("{side}_link{}", k + 1), 2.0 - 0.4 * k as f64);
            s += &joint(&format!("{side}_joint{}", k + 1), &parent, &format!("{side}_link{}", k + 1), axis, &xyz);
        }
        s
    };
    let (first, second) = if right_first {
        (arm("right", "-0.2"), arm("left", "0.2"))
    } else {
        (arm("left", "0.2"), arm("right", "-0.2"))
    };
    format!(r#"<robot name="two_arms">{}{first}{second}</robot>"#, link("torso", 5.0))
}

fn names(model: &Model) -> Vec<&str> {
    model.joint_names().collect()
}

#[test]
fn siblings_are_ordered_by_joint_name_not_by_file_order() {
    let right_first = load_str(&two_arms(true), &UrdfOptions::default()).unwrap();
    let left_first = load_str(&two_arms(false), &UrdfOptions::default()).unwrap();
    let expected = ["left_joint1", "left_joint2", "left_joint3", "right_joint1", "right_joint2", "right_joint3"];
    assert_eq!(names(&right_first), expected);
    assert_eq!(names(&left_first), expected);
    let frames = |m: &Model| m.frames.iter().map(|f| f.name.clone()).collect::<Vec<_>>();
    assert_eq!(frames(&right_first), frames(&left_first));
    assert_eq!(right_first.tip_frame().name, left_first.tip_frame().name);
    // the same model, so the same numbers, to the bit
    let (mut a, mut b) = (right_first.data(), left_first.data());
    let q = [0.3, -0.7, 1.1, 0.2, 0.5, -1.3];
    let (qd, qdd) = ([0.5; 6], [-0.25; 6]);
    assert_eq!(crba(&right_first, &mut a, &q).unwrap(), crba(&left_first, &mut b, &q).unwrap());
    assert_eq!(rnea(&right_first, &mut a, &q, &qd, &qdd).unwrap(), rnea(&left_first, &mut b, &q, &qd, &qdd).unwrap());
    let tip = right_first.tip;
    assert_eq!(
        frame_jacobian(&right_first, &mut a, &q, tip).unwrap(),
        frame_jacobian(&left_first, &mut b, &q, tip).unwrap()
    );
    assert_eq!(
        forward_kinematics(&right_first, &mut a, &q).unwrap(),
        forward_kinematics(&left_first, &mut b, &q).unwrap()
    );
}

#[test]
fn byte_wise_order_puts_capitals_and_digits_first() {
    // std::string's operator< (urdfdom's map) compares bytes: "B" < "a", "10" < "9"
    let text = format!(
        r#"<robot name="r">{}{}{}{}{}{}{}</robot>"#,
        link("base", 1.0),
        link("a", 1.0),
        link("b", 1.0),
        link("c", 1.0),
        joint("j9", "base", "a", "0 0 1", "0 0 0.1"),
        joint("j10", "base", "b", "0 0 1", "0 0 0.1"),
        joint("Jb", "base", "c", "0 0 1", "0 0 0.1"),
    );
    let model = load_str(&text, &UrdfOptions::default()).unwrap();
    assert_eq!(names(&model), ["Jb", "j10", "j9"]);
}

fn data(file: &str) -> String {
    format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// `joint_names` of `../shared/oracle/floating/{anymal_c,g1}.json` (Pinocchio 4.1).
const ANYMAL_C: [&str; 12] = [
    "LF_HAA", "LF_HFE", "LF_KFE", "LH_HAA", "LH_HFE", "LH_KFE", "RF_HAA", "RF_HFE", "RF_KFE", "RH_HAA", "RH_HFE",
    "RH_KFE",
];
const G1: [&str; 29] = [
    "left_hip_pitch_joint",
    "left_hip_roll_joint",
    "left_hip_yaw_joint",
    "left_knee_joint",
    "left_ankle_pitch_joint",
    "left_ankle_roll_joint",
    "right_hip_pitch_joint",
    "right_hip_roll_joint",
    "right_hip_yaw_joint",
    "right_knee_joint",
    "right_ankle_pitch_joint",
    "right_ankle_roll_joint",
    "waist_yaw_joint",
    "waist_roll_joint",
    "waist_pitch_joint",
    "left_shoulder_pitch_joint",
    "left_shoulder_roll_joint",
    "left_shoulder_yaw_joint",
    "left_elbow_joint",
    "left_wrist_roll_joint",
    "left_wrist_pitch_joint",
    "left_wrist_yaw_joint",
    "right_shoulder_pitch_joint",
    "right_shoulder_roll_joint",
    "right_shoulder_yaw_joint",
    "right_elbow_joint",
    "right_wrist_roll_joint",
    "right_wrist_pitch_joint",
    "right_wrist_yaw_joint",
];

#[test]
fn a_quadruped_and_a_humanoid_in_pinocchios_order() {
    let anymal = load_file(data("anymal_c.urdf").as_ref(), &UrdfOptions::default()).unwrap();
    assert_eq!(names(&anymal), ANYMAL_C);
    let g1 = load_file(data("g1.urdf").as_ref(), &UrdfOptions { root: Some("pelvis".into()), ..Default::default() })
        .unwrap();
    assert_eq!(names(&g1), G1);
}
