//! A chain 20 000 links deep goes through the loader, the engine, the code
//! generator and the command line without overflowing a stack: the walks are
//! iterative and O(n). What cannot be done is an error, never an abort.

use articulate_codegen::{Spec, MAX_DOF};
use articulate_runtime::algorithms::{aba, forward_kinematics};
use articulate_runtime::model::urdf::{load_str, UrdfOptions};
use std::process::Command;

const LINKS: usize = 20_000;

/// A URDF chain of `LINKS` links below `base`; joint `k` is revolute when
/// `moving(k)`, else fixed.
fn chain(moving: impl Fn(usize) -> bool) -> String {
    let mut s = String::from(r#"<robot name="deep"><link name="base"/>"#);
    for k in 0..LINKS {
        let parent = if k == 0 { "base".to_string() } else { format!("l{}", k - 1) };
        let kind = if moving(k) { "revolute" } else { "fixed" };
        s += &format!(
            r#"<link name="l{k}"><inertial><origin xyz="0 0 0.0005"/><mass value="0.01"/>
            <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>
            <joint name="j{k}" type="{kind}"><parent link="{parent}"/><child link="l{k}"/>
            <origin xyz="0 0 0.001" rpy="0 0 0.01"/><axis xyz="0 1 0"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
        );
    }
    s + "</robot>"
}

#[test]
fn a_deep_chain_of_fixed_links_loads_and_compiles() {
    let model = load_str(&chain(|k| k % 7000 == 0), &UrdfOptions::default()).unwrap();
    assert_eq!(model.dof(), 3);
    assert_eq!(model.frames.len(), LINKS + 1);
    let mut data = model.data();
    let poses = forward_kinematics(&model, &mut data, &[0.1, 0.2, 0.3]).unwrap();
    assert!(poses.iter().all(|x| x.trans.iter().all(|p| p.is_finite())));
    let qdd = aba(&model, &mut data, &[0.1, 0.2, 0.3], &[0.0; 3], &[0.0; 3]).unwrap();
    assert!(qdd.iter().all(|x| x.is_finite()));
    let functions = articulate_codegen::functions(&model, &Spec::new("Deep")).unwrap();
    assert_eq!(functions.len(), 11);
}

#[test]
fn a_deep_chain_of_moving_joints_loads_and_is_too_large_to_compile() {
    // (the engine's scratch would hold n × n matrices: 3.2 GB each at this size)
    let model = load_str(&chain(|_| true), &UrdfOptions::default()).unwrap();
    assert_eq!(model.dof(), LINKS);
    let e = articulate_codegen::functions(&model, &Spec::new("Deep")).unwrap_err().to_string();
    assert!(e.contains(&format!("{LINKS} degrees of freedom")) && e.contains(&format!("at most {MAX_DOF}")), "{e}");
}

#[test]
fn the_command_line_reads_a_deep_chain() {
    let dir = std::env::temp_dir().join(format!("articulate-deep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("deep.urdf");
    std::fs::write(&file, chain(|_| true)).unwrap();
    let run = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_articulate")).args(args).output().unwrap();
    let path = file.to_str().unwrap();
    let inspect = run(&["inspect", path]); // linear in size: about 220 bytes a link
    assert_eq!(inspect.status.code(), Some(0), "{}", String::from_utf8_lossy(&inspect.stderr));
    assert!(inspect.stdout.len() < 400 * LINKS, "inspect printed {} bytes", inspect.stdout.len());
    let q = vec!["0"; LINKS].join(",");
    let eval = run(&["eval", path, "--q", &q]);
    assert_eq!(eval.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&eval.stderr).contains("at most 2000"));
    let expand = run(&["expand", path]);
    assert_eq!(expand.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&expand.stderr).contains("degrees of freedom"));
    std::fs::remove_dir_all(&dir).unwrap();
}
