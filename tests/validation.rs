//! The loaders' validation: every bad description gives one exact message, and
//! every suspicious but acceptable one loads with one exact warning.

use articulate::runtime::model::urdf::{self, UrdfOptions};
use articulate::runtime::model::{dh, JointKind, Model, Warning};
use std::path::PathBuf;

// ---------------------------------------------------------------- URDF helpers

/// A URDF robot called `r` made of `body`.
fn robot(body: &str) -> String {
    format!("<robot name=\"r\">\n{body}\n</robot>\n")
}

/// A link with the given mass and diagonal inertia.
fn link_with(name: &str, mass: &str, ixx: &str, iyy: &str, izz: &str) -> String {
    format!(
        "<link name=\"{name}\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{ixx}\" iyy=\"{iyy}\" izz=\"{izz}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
    )
}

/// A link of 1 kg with inertia diag(0.1, 0.1, 0.1).
fn link(name: &str) -> String {
    link_with(name, "1", "0.1", "0.1", "0.1")
}

/// A joint of type `kind` from `parent` to `child`, with `extra` elements inside.
fn joint_with(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <axis xyz=\"0 0 1\"/>{extra}</joint>"
    )
}

/// A revolute joint about z with limits ±1.
fn revolute(name: &str, parent: &str, child: &str) -> String {
    joint_with(name, "revolute", parent, child, "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>")
}

/// A chain `base → j1 → a → j2 → b` of two revolute joints.
fn two_link_chain() -> String {
    robot(&[link("base"), link("a"), link("b"), revolute("j1", "base", "a"), revolute("j2", "a", "b")].concat())
}

fn urdf_error(text: &str, options: &UrdfOptions) -> String {
    match urdf::load_str(text, options) {
        Ok(m) => panic!("the URDF loaded ({} DoF), expected an error:\n{text}", m.dof()),
        Err(e) => e.to_string(),
    }
}

fn urdf_model(text: &str, options: &UrdfOptions) -> Model {
    urdf::load_str(text, options).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn warnings(m: &Model) -> Vec<String> {
    m.warnings.iter().map(Warning::to_string).collect()
}

// ------------------------------------------------------------- URDF: structure

#[test]
fn urdf_unknown_root_link() {
    let e = urdf_error(&two_link_chain(), &UrdfOptions::chain("nope", "b"));
    assert_eq!(e, "unknown link `nope` (root)");
}

#[test]
fn urdf_unknown_tip_link() {
    let e = urdf_error(&two_link_chain(), &UrdfOptions::tip("nope"));
    assert_eq!(e, "unknown link `nope` (tip)");
}

#[test]
fn urdf_tip_not_below_root() {
    let e = urdf_error(&two_link_chain(), &UrdfOptions::chain("b", "a"));
    assert_eq!(e, "tip link `a` is not below root link `b`");
}

#[test]
fn urdf_unknown_joint_to_lock() {
    let e = urdf_error(&two_link_chain(), &UrdfOptions::default().lock("j3", 0.5));
    assert_eq!(e, "unknown joint `j3` (lock)");
}

#[test]
fn urdf_non_finite_lock_value() {
    let e = urdf_error(&two_link_chain(), &UrdfOptions::default().lock("j2", f64::NAN));
    assert_eq!(e, "the lock value of joint `j2` is not a finite number");
}

#[test]
fn urdf_link_with_two_parents() {
    let text =
        robot(&[link("base"), link("a"), link("b"), revolute("j1", "base", "b"), revolute("j2", "a", "b")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "link `b` has two parents: it is the child of joints `j1` and `j2`");
}

#[test]
fn urdf_cycle() {
    // a → b → a, every link having one parent, the root `base` carrying c
    let text = robot(
        &[
            link("base"),
            link("c"),
            link("a"),
            link("b"),
            revolute("j1", "base", "c"),
            revolute("j2", "a", "b"),
            revolute("j3", "b", "a"),
        ]
        .concat(),
    );
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "the links form a cycle through link `a`");
}

#[test]
fn urdf_cycle_names_a_link_on_the_cycle() {
    // `d` hangs below the loop a → b → a: the message names a link of the loop
    let text = robot(
        &[
            link("d"),
            link("base"),
            link("a"),
            link("b"),
            revolute("j1", "a", "b"),
            revolute("j2", "b", "a"),
            revolute("j3", "b", "d"),
        ]
        .concat(),
    );
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "the links form a cycle through link `b`");
}

#[test]
fn urdf_several_roots() {
    let text = robot(&[link("base"), link("a"), link("other"), revolute("j1", "base", "a")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "the tree has several roots (links without a parent): `base`, `other`");
}

#[test]
fn urdf_joint_to_a_missing_link() {
    let text = robot(&[link("base"), link("a"), revolute("j1", "base", "a"), revolute("j2", "a", "ghost")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "unknown link `ghost` (child of joint `j2`)");
    let text = robot(&[link("base"), link("a"), revolute("j1", "ghost", "a")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "unknown link `ghost` (parent of joint `j1`)");
}

#[test]
fn urdf_duplicate_link_names() {
    let text = robot(&[link("base"), link("a"), link("a"), revolute("j1", "base", "a")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "two links are called `a`");
}

#[test]
fn urdf_duplicate_joint_names() {
    let text =
        robot(&[link("base"), link("a"), link("b"), revolute("j1", "base", "a"), revolute("j1", "a", "b")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "two joints are called `j1`");
}

#[test]
fn urdf_only_fixed_joints() {
    let text = robot(&[link("base"), link("a"), joint_with("j1", "fixed", "base", "a", "")].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "the robot has no moving joint (zero degrees of freedom)");
}

#[test]
fn urdf_without_links() {
    let e = urdf_error(&robot(""), &UrdfOptions::default());
    assert_eq!(e, "the robot has no moving joint (zero degrees of freedom)");
}

#[test]
fn urdf_malformed_xml() {
    let text = robot(&[link("base"), "<link name=\"a\">".to_string()].concat());
    let e = urdf_error(&text, &UrdfOptions::default());
    assert_eq!(e, "malformed URDF: Elements not properly nested");
    let e = urdf_error("<robot name=\"r\">\n<link name=\"a\n</robot>\n", &UrdfOptions::default());
    assert_eq!(e, "malformed URDF: No elements found");
}

#[test]
fn urdf_missing_element_or_bad_number() {
    let text = robot(
        &[link("base"), link("a"), "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/></joint>".into()]
            .concat(),
    );
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "malformed URDF: missing field `child`");
    let text = robot(&[link("base"), link_with("a", "heavy", "1", "1", "1"), revolute("j1", "base", "a")].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "malformed URDF: invalid float literal");
    let text = robot(&[link("base"), link("a"), joint_with("j1", "ball", "base", "a", "")].concat());
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        "malformed URDF: unknown variant `ball`, expected one of `revolute`, `continuous`, `prismatic`, `fixed`, \
         `floating`, `planar`, `spherical`"
    );
}

// --------------------------------------------------------------- URDF: numbers

#[test]
fn urdf_non_finite_joint_origin() {
    let origin = "<origin xyz=\"0 NaN 0\" rpy=\"0 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    let text = robot(&[link("base"), link("a"), joint_with("j1", "revolute", "base", "a", origin)].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the origin of joint `j1` is not a finite number");
    let origin = "<origin xyz=\"0 0 0\" rpy=\"inf 0 0\"/>";
    let text = robot(
        &[link("base"), link("a"), link("b"), revolute("j1", "base", "a"), joint_with("j2", "fixed", "a", "b", origin)]
            .concat(),
    );
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the origin of joint `j2` is not a finite number");
}

#[test]
fn urdf_non_finite_mass() {
    let text = robot(&[link("base"), link_with("a", "NaN", "1", "1", "1"), revolute("j1", "base", "a")].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the mass of link `a` is not a finite number");
    let text = robot(&[link("base"), link_with("a", "inf", "1", "1", "1"), revolute("j1", "base", "a")].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the mass of link `a` is not a finite number");
}

#[test]
fn urdf_non_finite_inertia_entry() {
    let text = robot(&[link("base"), link_with("a", "1", "1", "-inf", "1"), revolute("j1", "base", "a")].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the inertia of link `a` is not a finite number");
}

#[test]
fn urdf_non_finite_inertial_origin() {
    let a = link("a").replace("rpy=\"0 0 0\"", "rpy=\"0 NaN 0\"");
    let text = robot(&[link("base"), a, revolute("j1", "base", "a")].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the inertial origin of link `a` is not a finite number");
}

#[test]
fn urdf_negative_mass() {
    let text = robot(&[link("base"), link_with("a", "-2.5", "1", "1", "1"), revolute("j1", "base", "a")].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "link `a` has negative mass -2.5");
}

#[test]
fn urdf_inertia_not_positive_semi_definite() {
    let text = robot(&[link("base"), link_with("a", "1", "1", "-1", "1"), revolute("j1", "base", "a")].concat());
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        "link `a` has an invalid inertia tensor: it is not positive semi-definite (principal moments -1, 1, 1)"
    );
}

#[test]
fn urdf_zero_axis() {
    let text = robot(&[link("base"), link("a"), revolute("j1", "base", "a").replace("0 0 1", "0 0 0")].concat());
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        "joint `j1` has axis [0, 0, 0]: it must be a non-zero finite vector"
    );
}

#[test]
fn urdf_non_finite_limits() {
    let limit = "<limit lower=\"NaN\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    let text = robot(&[link("base"), link("a"), joint_with("j1", "revolute", "base", "a", limit)].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "the lower limit of joint `j1` is not a finite number");
}

#[test]
fn urdf_limits_lower_above_upper() {
    let limit = "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>";
    let text = robot(&[link("base"), link("a"), joint_with("j1", "revolute", "base", "a", limit)].concat());
    assert_eq!(urdf_error(&text, &UrdfOptions::default()), "joint `j1` has limits [1, -1]: lower > upper");
}

// ----------------------------------------------------------- URDF: joint types

#[test]
fn urdf_floating_joint() {
    let text = robot(&[link("base"), link("a"), joint_with("j1", "floating", "base", "a", "")].concat());
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        "joint `j1` is of type `floating`, which is not supported (revolute, continuous, prismatic and fixed are)"
    );
}

#[test]
fn urdf_planar_joint() {
    let text = robot(&[link("base"), link("a"), joint_with("j1", "planar", "base", "a", "")].concat());
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        "joint `j1` is of type `planar`, which is not supported (revolute, continuous, prismatic and fixed are)"
    );
}

// ------------------------------------------------------------- URDF: warnings

#[test]
fn urdf_triangle_inequality_is_a_warning() {
    let text = robot(&[link("base"), link_with("l1", "0", "0", "0.35", "0"), revolute("j1", "base", "l1")].concat());
    let m = urdf_model(&text, &UrdfOptions::default());
    assert_eq!(m.dof(), 1);
    assert_eq!(
        warnings(&m),
        [
            "link `l1`: principal moments (0, 0, 0.35) break the triangle inequality (no real body has them)",
            "the mass matrix is singular at every state: nothing that joint `j1` moves has inertia about its axis \
             (give its links mass and inertia), so there is no forward dynamics"
        ]
    );
}

#[test]
fn urdf_revolute_without_limit_is_continuous() {
    let text = robot(&[link("base"), link("a"), joint_with("j1", "revolute", "base", "a", "")].concat());
    let m = urdf_model(&text, &UrdfOptions::default());
    assert_eq!(m.joints[0].kind, JointKind::Continuous);
    assert_eq!(m.joints[0].limits, None);
    assert_eq!(warnings(&m), ["joint `j1` is revolute without limits: treated as continuous"]);
}

#[test]
fn urdf_mimic_is_ignored_with_a_warning() {
    let mimic = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"j1\" multiplier=\"-1\"/>";
    let text = robot(
        &[
            link("base"),
            link("a"),
            link("b"),
            revolute("j1", "base", "a"),
            joint_with("j2", "revolute", "a", "b", mimic),
        ]
        .concat(),
    );
    let m = urdf_model(&text, &UrdfOptions::default());
    assert_eq!(m.dof(), 2);
    assert_eq!(
        warnings(&m),
        ["joint `j2`: <mimic joint=\"j1\"> ignored, the joint is an independent degree of freedom"]
    );
}

#[test]
fn urdf_off_chain_joint_is_locked_with_a_warning() {
    // base → j1 → a → j2 → b, and a side branch a → side → c
    let text = robot(
        &[
            link("base"),
            link("a"),
            link("b"),
            link("c"),
            revolute("j1", "base", "a"),
            revolute("j2", "a", "b"),
            revolute("side", "a", "c"),
        ]
        .concat(),
    );
    let m = urdf_model(&text, &UrdfOptions::tip("b"));
    assert_eq!(m.joint_names().collect::<Vec<_>>(), ["j1", "j2"]);
    assert_eq!(m.tip_frame().name, "b");
    assert_eq!(m.total_mass(), 3.0, "link c keeps its mass");
    assert_eq!(
        warnings(&m),
        ["joint `side` is off the chain from root to tip: locked at 0 (lock it to choose the value)"]
    );
    // locking it explicitly silences the warning
    let m = urdf_model(&text, &UrdfOptions::tip("b").lock("side", 0.3));
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
}

// ------------------------------------------------------------------ DH helpers

/// A DH row called `name`; each `extra` (key, value) replaces the default of
/// that key (an empty value removes it) or adds a line.
fn row(name: &str, extra: &[(&str, &str)]) -> String {
    let mut keys = vec![
        ("name", format!("\"{name}\"")),
        ("type", "\"revolute\"".to_string()),
        ("a", "0.5".to_string()),
        ("alpha", "0.0".to_string()),
        ("d", "0.0".to_string()),
        ("theta_offset", "0.0".to_string()),
        ("qlim", "[-1.0, 1.0]".to_string()),
        ("mass", "1.0".to_string()),
        ("com", "[-0.25, 0.0, 0.0]".to_string()),
        ("inertia", "{ ixx = 0.1, iyy = 0.1, izz = 0.1, ixy = 0.0, ixz = 0.0, iyz = 0.0 }".to_string()),
    ];
    for (key, value) in extra {
        match keys.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = value.to_string(),
            None => keys.push((key, value.to_string())),
        }
    }
    let lines: String = keys.iter().filter(|(_, v)| !v.is_empty()).map(|(k, v)| format!("{k} = {v}\n")).collect();
    format!("\n[[joint]]\n{lines}")
}

/// A DH table header: `extra` lines after name, convention and gravity.
fn header(convention: &str, extra: &str) -> String {
    format!("name = \"t\"\nconvention = \"{convention}\"\ngravity = [0.0, 0.0, -9.81]\n{extra}")
}

/// A standard-DH table of two rows, the second one with `extra` keys.
fn table(extra: &[(&str, &str)]) -> String {
    header("standard_dh", "tip_frame = \"link2\"\n") + &row("j1", &[]) + &row("j2", extra)
}

fn dh_error(text: &str) -> String {
    match dh::load_str(text) {
        Ok(m) => panic!("the table loaded ({} DoF), expected an error:\n{text}", m.dof()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn dh_table_helper_is_valid() {
    let m = dh::load_str(&table(&[])).unwrap();
    assert_eq!(m.dof(), 2);
    assert!(m.warnings.is_empty());
}

// ---------------------------------------------------------------- DH: the TOML

#[test]
fn dh_unknown_key_in_a_joint_row() {
    assert_eq!(
        dh_error(&table(&[("lenght", "0.5")])),
        "invalid DH table: TOML parse error at line 29, column 1\n   |\n29 | lenght = 0.5\n   | ^^^^^^\n\
         unknown field `lenght`, expected one of `name`, `type`, `a`, `alpha`, `d`, `theta_offset`, `qlim`, `mass`, \
         `com`, `inertia`"
    );
}

#[test]
fn dh_missing_key() {
    // the error points at the `[[joint]]` header of the second row
    assert_eq!(
        dh_error(&table(&[("mass", "")])),
        "invalid DH table: TOML parse error at line 18, column 1\n   |\n18 | [[joint]]\n   | ^^^^^^^^^\n\
         missing field `mass`"
    );
}

#[test]
fn dh_unknown_convention() {
    let text = header("craig", "tip_frame = \"link1\"\n") + &row("j1", &[]);
    assert_eq!(
        dh_error(&text),
        "invalid DH table: TOML parse error at line 2, column 14\n  |\n2 | convention = \"craig\"\n  |              \
         ^^^^^^^\nunknown variant `craig`, expected `standard_dh` or `modified_dh`"
    );
}

#[test]
fn dh_unknown_joint_type() {
    assert_eq!(
        dh_error(&table(&[("type", "\"spherical\"")])),
        "invalid DH table: TOML parse error at line 20, column 8\n   |\n20 | type = \"spherical\"\n   |        \
         ^^^^^^^^^^^\nunknown variant `spherical`, expected `revolute` or `prismatic`"
    );
}

// ------------------------------------------------------------ DH: the tip frame

#[test]
fn dh_tip_frame_without_tool_must_be_the_last_frame() {
    let text = header("standard_dh", "tip_frame = \"flange\"\n") + &row("j1", &[]) + &row("j2", &[]);
    assert_eq!(dh_error(&text), "tip_frame `flange` must be `link2` (DH frame {2}) when there is no tool");
}

#[test]
fn dh_tip_frame_naming_a_dh_frame_with_a_tool() {
    let tool = "tip_frame = \"link2\"\ntool = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 0.0] }\n";
    let text = header("standard_dh", tool) + &row("j1", &[]) + &row("j2", &[]);
    assert_eq!(dh_error(&text), "tip_frame `link2` names a DH frame, but a tool is given: name the tool frame");
    let text = text.replace("\"link2\"", "\"link0\"");
    assert_eq!(dh_error(&text), "tip_frame `link0` names a DH frame, but a tool is given: name the tool frame");
}

#[test]
fn dh_tool_frame() {
    let tool = "tip_frame = \"flange\"\ntool = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 0.0] }\n";
    let text = header("modified_dh", tool) + &row("j1", &[]) + &row("j2", &[]);
    let m = dh::load_str(&text).unwrap();
    assert_eq!(m.tip_frame().name, "flange");
}

// -------------------------------------------------------------- DH: the numbers

#[test]
fn dh_qlim_lower_above_upper() {
    assert_eq!(dh_error(&table(&[("qlim", "[1.0, -1.0]")])), "DH row 2 (joint `j2`): qlim [1, -1] has lower > upper");
}

#[test]
fn dh_non_finite_parameter() {
    assert_eq!(dh_error(&table(&[("d", "nan")])), "`d` of DH row 2 (joint `j2`) is not a finite number");
    assert_eq!(dh_error(&table(&[("mass", "inf")])), "the mass of link `link2` is not a finite number");
}

#[test]
fn dh_negative_mass() {
    assert_eq!(dh_error(&table(&[("mass", "-1.5")])), "link `link2` has negative mass -1.5");
}

#[test]
fn dh_inertia_not_positive_semi_definite() {
    let inertia = "{ ixx = 0.1, iyy = -0.2, izz = 0.1, ixy = 0.0, ixz = 0.0, iyz = 0.0 }";
    assert_eq!(
        dh_error(&table(&[("inertia", inertia)])),
        "link `link2` has an invalid inertia tensor: it is not positive semi-definite (principal moments -0.2, 0.1, 0.1)"
    );
}

#[test]
fn dh_duplicate_joint_names() {
    let text = header("standard_dh", "tip_frame = \"link2\"\n") + &row("j1", &[]) + &row("j1", &[]);
    assert_eq!(dh_error(&text), "two joints are called `j1`");
}

#[test]
fn dh_zero_joints() {
    let text = header("standard_dh", "tip_frame = \"link0\"\njoint = []\n");
    assert_eq!(dh_error(&text), "the robot has no moving joint (zero degrees of freedom)");
    let text = header("standard_dh", "tip_frame = \"link1\"\njoint = []\n");
    assert_eq!(dh_error(&text), "the robot has no moving joint (zero degrees of freedom)");
    let text = header("standard_dh", "tip_frame = \"link1\"\n");
    assert_eq!(dh_error(&text), "the robot has no moving joint (zero degrees of freedom)");
}

// ----------------------------------------------------------------- DH: the PUMA

fn descriptions() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/descriptions")
}

#[test]
fn puma560_loads_with_triangle_inequality_warnings() {
    // link 1 is the rotor-like diag(0, 0.35, 0); link 3's diag(0.066, 0.086, 0.0125)
    // of roboticstoolbox-python breaks the inequality too: 0.066 + 0.0125 < 0.086
    let m = dh::load_file(&descriptions().join("puma560.toml")).unwrap();
    assert_eq!(m.dof(), 6);
    assert_eq!(
        warnings(&m),
        [
            "link `link1`: principal moments (0, 0, 0.35) break the triangle inequality (no real body has them)",
            "link `link3`: principal moments (0.0125, 0.066, 0.086) break the triangle inequality (no real body has them)"
        ]
    );
    let links: Vec<&str> = m
        .warnings
        .iter()
        .filter_map(|w| match w {
            Warning::TriangleInequality { link, .. } => Some(link.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(links, ["link1", "link3"]);
}

// -------------------------------------------------------------------- files

/// A fresh directory under the system's temporary directory.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("articulate-validation-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn missing_file_names_its_path() {
    let dir = temp_dir("missing");
    let path = dir.join("no-such-robot.urdf");
    let e = Model::from_file(&path, &UrdfOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), format!("cannot read `{}`: No such file or directory (os error 2)", path.display()));
    let path = path.with_extension("toml");
    let e = Model::from_file(&path, &UrdfOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), format!("cannot read `{}`: No such file or directory (os error 2)", path.display()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn errors_in_a_file_are_prefixed_by_its_path() {
    let dir = temp_dir("bad");
    let urdf = dir.join("bad.urdf");
    let text = robot(&[link("base"), link_with("a", "-1", "1", "1", "1"), revolute("j1", "base", "a")].concat());
    std::fs::write(&urdf, text).unwrap();
    let e = Model::from_file(&urdf, &UrdfOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), format!("{}: link `a` has negative mass -1", urdf.display()));
    let toml = dir.join("bad.toml");
    std::fs::write(&toml, table(&[("qlim", "[1.0, -1.0]")])).unwrap();
    let e = Model::from_file(&toml, &UrdfOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), format!("{}: DH row 2 (joint `j2`): qlim [1, -1] has lower > upper", toml.display()));
    let root = UrdfOptions { root: Some("link0".into()), ..Default::default() };
    let e = Model::from_file(&toml, &root).unwrap_err();
    assert_eq!(e.to_string(), format!("{}: root, lock and floating apply to URDF files only", toml.display()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_default_tip_is_the_last_leaf_that_moves() {
    let path = format!("{}/robots/descriptions/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = articulate::runtime::Model::from_urdf_file(path, &UrdfOptions::default()).unwrap();
    assert!(model.tip_frame().joint.is_some(), "tip `{}` does not move", model.tip_frame().name);
    assert_eq!(model.tip_frame().name, "tool0");
}

// ----------------------------------------------- singular mass matrices and the builder

#[test]
fn a_mass_matrix_singular_everywhere_is_a_warning_and_forward_dynamics_an_error() {
    use articulate::runtime::algorithms::{aba, solve_mass_matrix};
    use articulate::runtime::model::dh::{DhJoint, DhTable};
    use articulate::runtime::GenericRobot;
    use nalgebra::Matrix3;
    // a massless DH wrist (`DhJoint::revolute` carries no body): nothing turns about joint3
    let arm = DhTable::standard("arm")
        .joint(DhJoint::revolute(0.5, 0.0, 0.0).body(2.0, [-0.25, 0.0, 0.0], Matrix3::identity() * 0.05))
        .joint(DhJoint::revolute(0.4, 0.0, 0.0).body(1.0, [-0.2, 0.0, 0.0], Matrix3::identity() * 0.02))
        .joint(DhJoint::revolute(0.1, 0.0, 0.0))
        .build()
        .unwrap();
    assert_eq!(
        warnings(&arm),
        ["the mass matrix is singular at every state: nothing that joint `joint3` moves has inertia about its axis \
          (give its links mass and inertia), so there is no forward dynamics"]
    );
    let mut data = arm.data();
    let (q, zero) = ([0.3, -0.5, 0.7], [0.0; 3]);
    let e = aba(&arm, &mut data, &q, &zero, &zero).unwrap_err().to_string();
    assert_eq!(
        e,
        "the mass matrix is singular at this state: the pivot of joint `joint3` is 0e0 (nothing it moves has inertia about its axis)"
    );
    let e = solve_mass_matrix(&arm, &mut data, &q, &zero).unwrap_err().to_string();
    assert!(e.contains("joint `joint3`"), "{e}");
    let robot = GenericRobot::<3>::new(arm).unwrap();
    assert!(robot.try_forward_dynamics(&q, &zero, &zero).is_err());
    use articulate::runtime::Robot;
    assert!(robot.forward_dynamics(&q, &zero, &zero).iter().all(|x| x.is_nan()), "NaN, not a number that looks right");
}

#[test]
fn a_point_mass_on_the_axis_is_singular_through_rounding() {
    // the COM lies on the (tilted) joint axis: M = 0 up to rounding of the tilt
    let text = robot(
        &[
            link("base"),
            "<link name=\"a\"><inertial><origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/><mass value=\"3\"/>\
             <inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
                .into(),
            "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/>\
             <origin xyz=\"0 0 0\" rpy=\"0.3 0.4 0.5\"/><axis xyz=\"0 0 1\"/></joint>"
                .into(),
        ]
        .concat(),
    );
    let m = urdf_model(&text, &UrdfOptions::default());
    assert!(warnings(&m).iter().any(|w| w.contains("joint `j1`") && w.contains("singular")), "{:?}", warnings(&m));
}

#[test]
fn a_well_posed_robot_has_no_singular_warning() {
    let m = urdf_model(&two_link_chain(), &UrdfOptions::default());
    assert!(warnings(&m).is_empty(), "{:?}", warnings(&m));
}

#[test]
fn the_builder_refuses_joints_it_has_not_seen() {
    use articulate::runtime::model::ModelBuilder;
    use articulate::runtime::spatial::Transform;
    use nalgebra::{Matrix3, Vector3};
    let mut b = ModelBuilder::new("r", "base", Vector3::zeros());
    let id = Transform::identity();
    // itself, forward, out of range: all "not added yet"
    for parent in [0, 1, 7] {
        let e = b.add_joint("j", JointKind::Revolute, Vector3::z(), Some(parent), id, None).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("the parent of joint `j` is joint index {parent}, but there are 0 joints (a parent is added before its children)")
        );
    }
    let j = b.add_joint("j", JointKind::Continuous, Vector3::z(), None, id, None).unwrap();
    let e = b.add_body("l", Some(j + 1), &id, 1.0, Vector3::zeros(), Matrix3::identity()).unwrap_err();
    assert!(e.to_string().starts_with("the joint of link `l` is joint index 1, but there are 1 joints"), "{e}");
    let e = b.add_frame("f", Some(5), id).unwrap_err();
    assert!(e.to_string().starts_with("the joint of frame `f` is joint index 5"), "{e}");
    assert!(b.add_body("l", Some(j), &id, 1.0, Vector3::zeros(), Matrix3::identity()).is_ok());
    let e = b.add_joint("j", JointKind::Continuous, Vector3::z(), Some(j), id, None).unwrap_err();
    assert_eq!(e.to_string(), "two joints are called `j`");
    assert_eq!(b.build().unwrap().dof(), 1);
}

#[test]
fn frame_indices_and_scratch_are_checked() {
    use articulate::runtime::algorithms::{
        frame_forward_kinematics, frame_jacobian, frame_jacobian_dot_times_qd, frame_pose,
    };
    let m = urdf_model(&two_link_chain(), &UrdfOptions::default());
    let other =
        urdf_model(&robot(&[link("base"), link("a"), revolute("j1", "base", "a")].concat()), &UrdfOptions::default());
    let mut data = m.data();
    let q = [0.1, 0.2];
    let k = m.frames.len();
    let out_of_range = format!("frame index {k} is out of range: the model has {k} frames");
    assert_eq!(frame_jacobian(&m, &mut data, &q, k).unwrap_err().to_string(), out_of_range);
    assert_eq!(frame_jacobian_dot_times_qd(&m, &mut data, &q, &q, k).unwrap_err().to_string(), out_of_range);
    assert_eq!(frame_forward_kinematics(&m, &mut data, &q, k).unwrap_err().to_string(), out_of_range);
    assert_eq!(frame_pose(&m, &data, k).unwrap_err().to_string(), out_of_range);
    let mut wrong = other.data();
    let e = frame_jacobian(&m, &mut wrong, &q, 1).unwrap_err().to_string();
    assert_eq!(e, "the scratch `Data` was made for another model (make it with `Data::new(&model)`)");
    assert!(frame_pose(&m, &wrong, 1).is_err());
}
