//! Bad input is an error, never a panic: the bundled URDFs and DH tables,
//! mangled at random (spans cut, repeated or moved, numbers replaced by odd
//! ones), go through the loaders; whatever loads goes through the engine at a
//! few joint positions, and the first few through `robot!`'s code generator.
//! Every call must return, `Ok` or `Err`, without panicking.

use articulate::robots::descriptions::{PANDA_URDF, PUMA560_TOML, UR5_URDF};
use articulate::runtime::algorithms::{aba, crba, forward_kinematics, frame_jacobian, rnea};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::model::urdf::{self, UrdfOptions};
use articulate::runtime::model::{dh, Model};
use articulate_codegen::Spec;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Odd numbers and words to put where a number was.
const ODD: [&str; 10] = ["nan", "-inf", "1e400", "-1", "0", "1e-320", "", "x", "1 2", "3.0e"];

/// One mangling of `text` chosen by `(kind, a, b, c)`.
fn mangle(text: &str, kind: u8, a: usize, b: usize, c: usize) -> String {
    let chars: Vec<char> = text.chars().collect();
    let n = chars.len();
    let (i, j) = ((a % n).min(b % n), (a % n).max(b % n).min(a % n + 400));
    let span: String = chars[i..j].iter().collect();
    let (head, tail): (String, String) = (chars[..i].iter().collect(), chars[j..].iter().collect());
    match kind % 4 {
        0 => head + &tail,                 // a span cut out
        1 => head + &span + &span + &tail, // a span repeated
        2 => {
            // a span moved elsewhere
            let rest: Vec<char> = (head + &tail).chars().collect();
            let k = c % (rest.len() + 1);
            rest[..k].iter().collect::<String>() + &span + &rest[k..].iter().collect::<String>()
        }
        _ => {
            // every number in the span replaced by an odd one
            let mut out = head;
            let mut number = false;
            for ch in span.chars() {
                let digit = ch.is_ascii_digit() || ch == '.';
                if digit && !number {
                    out += ODD[c % ODD.len()];
                }
                if !digit {
                    out.push(ch);
                }
                number = digit;
            }
            out + &tail
        }
    }
}

/// Loaded models also compiled by `robot!`'s code generator, per input class
/// (each takes a fraction of a second; the engine runs on all of them).
const COMPILED: usize = 20;

/// `Ok` results must be finite numbers (an `Err` is fine).
fn finite<'a, E: std::fmt::Display>(what: &str, r: Result<impl IntoIterator<Item = &'a f64>, E>) {
    if let Ok(values) = r {
        assert!(values.into_iter().all(|x| x.is_finite()), "{what}: Ok with a non-finite entry");
    }
}

/// Runs the engine on a loaded model at zero and at a few other positions:
/// every result is finite or an `Err`.
fn exercise(model: &Model) {
    let n = model.dof();
    let mut data = model.data();
    for q in [vec![0.0; n], vec![0.7; n], vec![-2.0; n]] {
        let v = vec![0.3; n];
        let poses = forward_kinematics(model, &mut data, &q)
            .map(|p| p.iter().flat_map(|x| x.rot.iter().chain(x.trans.iter())).copied().collect::<Vec<_>>());
        finite("forward kinematics", poses.as_ref().map(|p| p.iter()));
        finite("jacobian", frame_jacobian(model, &mut data, &q, model.tip).map(|j| j.iter()));
        finite("mass matrix", crba(model, &mut data, &q).map(|m| m.iter()));
        finite("rnea", rnea(model, &mut data, &q, &v, &v).map(|t| t.iter()));
        finite("forward dynamics", aba(model, &mut data, &q, &v, &v).map(|a| a.iter()));
    }
}

/// Mangles `text` `count` times (seeded), loads each with `load` and exercises
/// what loads; panics are caught and reported with the input. Returns how many loaded.
fn survive_all(text: &str, count: usize, load: impl Fn(&str) -> Option<Model>) -> usize {
    let mut rng = Xorshift64::new(11);
    let mut loaded = 0;
    for _ in 0..count {
        let [kind, a, b, c] = [0; 4].map(|_| rng.next_u64() as usize);
        let mangled = mangle(text, kind as u8, a, b, c);
        let outcome = catch_unwind(AssertUnwindSafe(|| match load(&mangled) {
            Some(model) => {
                exercise(&model);
                if loaded < COMPILED {
                    // an error (a singular mass matrix, too many joints) is fine; a panic is not
                    let _ = articulate_codegen::expand(&model, &Spec::new("Mangled"));
                }
                true
            }
            None => false,
        }));
        match outcome {
            Ok(ok) => loaded += usize::from(ok),
            Err(_) => panic!("panicked on this input:\n{mangled}"),
        }
    }
    loaded
}

#[test]
fn mangled_urdfs_are_errors_not_panics() {
    for (robot, text, tip) in [("panda", PANDA_URDF, "panda_hand_tcp"), ("ur5", UR5_URDF, "tool0")] {
        for (what, options) in [("whole trees", UrdfOptions::default()), ("chains", UrdfOptions::tip(tip))] {
            let loaded = survive_all(text, 1000, |t| urdf::load_str(t, &options).ok());
            eprintln!("{robot}: {loaded} of 1000 mangled URDFs loaded as {what}");
            // both outcomes are exercised: some manglings still load, most do not
            assert!((10..900).contains(&loaded), "{loaded} of 1000 loaded");
        }
    }
}

#[test]
fn mangled_dh_tables_are_errors_not_panics() {
    let loaded = survive_all(PUMA560_TOML, 1000, |t| dh::load_str(t).ok());
    eprintln!("{loaded} of 1000 mangled DH tables loaded");
    assert!((10..900).contains(&loaded), "{loaded} of 1000 loaded");
}
