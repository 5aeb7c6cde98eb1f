//! The schema's value types that the attribute alone decides: names that are not blank, repeat
//! counts, and the white space that is the only text leaf elements may hold.

use super::pattern::{class, class_body, whitespace};
use super::write::Xsd;

pub(super) fn values(x: &mut Xsd) {
    x.section("Values");
    let ws = class(whitespace());
    let not_ws = format!("[^{}]", class_body(whitespace()));

    x.blank();
    x.open("xs:simpleType", &[("name", "Name")]);
    x.doc("A name, label or task path: any text but an empty or blank one (TML0115).");
    x.open("xs:restriction", &[("base", "xs:string")]);
    x.empty(
        "xs:pattern",
        &[("value", &format!("[\\s\\S]*{not_ws}[\\s\\S]*"))],
    );
    x.close("xs:restriction");
    x.close("xs:simpleType");

    x.blank();
    x.open("xs:simpleType", &[("name", "RepeatTimes")]);
    x.doc(
        "A positive integer up to 4294967295, digits only, white space around it allowed \
         (else TML0410).",
    );
    x.open("xs:restriction", &[("base", "xs:string")]);
    x.empty(
        "xs:pattern",
        &[(
            "value",
            &format!("{ws}*0*({}){ws}*", at_most(u32::MAX as u64)),
        )],
    );
    x.close("xs:restriction");
    x.close("xs:simpleType");

    x.blank();
    x.open("xs:simpleType", &[("name", "NoText")]);
    x.doc("No text: only white space may stand between the tags (TML0009).");
    x.open("xs:restriction", &[("base", "xs:string")]);
    x.empty("xs:pattern", &[("value", "[ \t\r\n]*")]);
    x.close("xs:restriction");
    x.close("xs:simpleType");
}

/// A regular expression for the decimal numbers from 1 to `max` without leading zeros.
fn at_most(max: u64) -> String {
    let digits: Vec<u8> = max.to_string().bytes().map(|b| b - b'0').collect();
    let n = digits.len();
    let mut alternatives = Vec::new();
    // Fewer digits than `max`.
    if n > 1 {
        alternatives.push(if n == 2 {
            "[1-9]".to_string()
        } else {
            format!("[1-9][0-9]{{0,{}}}", n - 2)
        });
    }
    // As many digits: the same prefix, then a smaller digit, then anything.
    for i in 0..n {
        let low = if i == 0 { 1 } else { 0 };
        let d = digits[i];
        if d > low {
            let prefix: String = digits[..i].iter().map(|d| (b'0' + d) as char).collect();
            let rest = n - i - 1;
            let range = if d - 1 == low {
                format!("{low}")
            } else {
                format!("[{low}-{}]", d - 1)
            };
            let tail = match rest {
                0 => String::new(),
                1 => "[0-9]".to_string(),
                r => format!("[0-9]{{{r}}}"),
            };
            alternatives.push(format!("{prefix}{range}{tail}"));
        }
    }
    alternatives.push(max.to_string());
    alternatives.join("|")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_most_covers_exactly_one_to_max() {
        for max in [1u64, 9, 10, 19, 20, 99, 100, 305, 4294967295] {
            let regex = at_most(max);
            for alternative in regex.split('|') {
                assert!(!alternative.is_empty(), "{regex}");
            }
            // The values themselves are matched by xmllint in tests/schema.rs.
            assert!(regex.ends_with(&max.to_string()), "{regex}");
        }
        assert_eq!(at_most(9), "[1-8]|9");
        assert_eq!(at_most(20), "[1-9]|1[0-9]|20");
        assert_eq!(at_most(305), "[1-9][0-9]{0,1}|[1-2][0-9]{2}|30[0-4]|305");
    }
}
