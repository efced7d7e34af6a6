//! Numbers for people (short) and for programs (JSON, full precision).

use std::fmt::Write;

/// `x` to 6 significant digits, trailing zeros dropped: `0.785398`, `17.4`, `4e-5`.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        trim_zeros(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.5e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exponent}", trim_zeros(mantissa.to_string()))
    }
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `[x, y, z]` with [`num`]; rounding noise below 1e-12 shows as 0.
pub fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| num(if x.abs() < 1e-12 { 0.0 } else { x })).collect();
    format!("[{}]", items.join(", "))
}

/// `x` with 6 decimals, for tables (no `-0.000000`).
pub fn fixed(x: f64) -> String {
    let s = format!("{x:.6}");
    if s.trim_start_matches('-').bytes().all(|b| b == b'0' || b == b'.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A table: a header row of column names, then labelled rows of numbers,
/// right-aligned, each line indented by `indent`.
pub fn table(out: &mut String, indent: &str, columns: &[&str], rows: &[(&str, Vec<f64>)]) {
    let label_width = rows.iter().map(|(l, _)| l.chars().count()).max().unwrap_or(0);
    let cells: Vec<Vec<String>> = rows.iter().map(|(_, r)| r.iter().map(|&x| fixed(x)).collect()).collect();
    let width = |j: usize| {
        let name = columns.get(j).map_or(0, |c| c.chars().count());
        cells.iter().filter_map(|r| r.get(j)).map(|c| c.len()).max().unwrap_or(0).max(name)
    };
    let widths: Vec<usize> = (0..cells.iter().map(Vec::len).max().unwrap_or(0)).map(width).collect();
    if !columns.is_empty() {
        let _ = write!(out, "{indent}{:label_width$}", "");
        for (c, w) in columns.iter().zip(&widths) {
            let _ = write!(out, "  {c:>w$}");
        }
        out.push('\n');
    }
    for ((label, _), row) in rows.iter().zip(&cells) {
        let _ = write!(out, "{indent}{label:<label_width$}");
        for (c, w) in row.iter().zip(&widths) {
            let _ = write!(out, "  {c:>w$}");
        }
        out.push('\n');
    }
}

/// A JSON object with its keys in the given order, one key a line; the values
/// are compact JSON (serde_json prints every `f64` so that it reads back exactly).
pub fn json_object(entries: &[(&str, serde_json::Value)]) -> String {
    let mut out = String::from("{\n");
    for (k, (key, value)) in entries.iter().enumerate() {
        let comma = if k + 1 < entries.len() { "," } else { "" };
        let _ = writeln!(out, "  {}: {value}{comma}", serde_json::Value::from(*key));
    }
    out.push_str("}\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(17.4), "17.4");
        assert_eq!(num(-0.36379999999999996), "-0.3638");
        assert_eq!(num(std::f64::consts::FRAC_PI_2), "1.5708");
        assert_eq!(num(-2.792526803190927), "-2.79253");
        assert_eq!(num(4e-5), "4e-5");
        assert_eq!(num(-9.81), "-9.81");
        assert_eq!(num(123456789.0), "1.23457e8");
        assert_eq!(list(&[0.0, 1.2e-18, 1.0]), "[0, 0, 1]");
        assert_eq!(fixed(-1e-12), "0.000000");
        assert_eq!(fixed(-0.5), "-0.500000");
    }

    #[test]
    fn json_keeps_the_order_and_the_precision() {
        let s = json_object(&[("b", 0.1f64.into()), ("a", serde_json::json!([[1.0, 2.0]]))]);
        assert_eq!(s, "{\n  \"b\": 0.1,\n  \"a\": [[1.0,2.0]]\n}\n");
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["b"].as_f64(), Some(0.1));
    }
}
