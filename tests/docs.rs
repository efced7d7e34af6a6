//! The README stays short (at most 12 KB) and every relative link of the
//! README and the guides (`docs/*.md`) leads to a file that exists, and to a
//! heading that exists when it names one (`file.md#heading`, GitHub's anchors).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The documents: the README and every guide.
fn documents() -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    docs.insert(0, root().join("README.md"));
    docs
}

/// GitHub's anchor of a heading: lower case, spaces to `-`, punctuation but
/// `-` and `_` dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(text: &str) -> Vec<String> {
    text.lines().filter(|l| l.starts_with('#')).map(|l| anchor(l.trim_start_matches('#'))).collect()
}

/// The targets of the markdown links `[..](target)` in `text` that are not URLs.
fn links(text: &str) -> Vec<String> {
    let mut out = vec![];
    for (i, _) in text.match_indices("](") {
        let rest = &text[i + 2..];
        if let Some(end) = rest.find(')') {
            let target = &rest[..end];
            if !target.contains("://") && !target.is_empty() {
                out.push(target.to_string());
            }
        }
    }
    out
}

#[test]
fn the_readme_is_short() {
    let size = std::fs::metadata(root().join("README.md")).unwrap().len();
    assert!(size <= 12 * 1024, "README.md is {size} bytes: the guides in docs/ are the place for the rest");
}

#[test]
fn every_link_leads_somewhere() {
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let dir = doc.parent().unwrap();
        for link in links(&text) {
            let (file, heading) = link.split_once('#').map_or((link.as_str(), None), |(f, h)| (f, Some(h)));
            let target: &Path = if file.is_empty() { &doc } else { &dir.join(file) };
            assert!(target.exists(), "{}: link `{link}`: no file {}", doc.display(), target.display());
            if let Some(h) = heading {
                let headings = anchors(&std::fs::read_to_string(target).unwrap());
                assert!(headings.iter().any(|a| a == h), "{}: link `{link}`: no heading #{h}", doc.display());
            }
        }
    }
}
