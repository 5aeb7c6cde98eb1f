//! A comparison of a parameter's value with a constant (S6): the same rule as the reference
//! interpreter's `compare`, written again on purpose. The interpreter is the oracle the VM is
//! tested against (`tests/vm_equivalence.rs`); an oracle that shared the VM's code would not test
//! it.

use super::vehicle::ParamRef;
use crate::program::Comparison;
use std::cmp::Ordering;

/// The constant a parameter is compared with, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Expected {
    Number(f64),
    Enum(u32),
    Bool(bool),
}

pub(crate) fn compare(actual: ParamRef<'_>, comparison: Comparison, expected: Expected) -> bool {
    let ordering = match (actual, expected) {
        (ParamRef::Number(a), Expected::Number(b)) => a.partial_cmp(&b),
        (ParamRef::Enum(a), Expected::Enum(b)) => Some(a.cmp(&b)),
        (ParamRef::Bool(a), Expected::Bool(b)) => Some(a.cmp(&b)),
        (ParamRef::Set(items), Expected::Number(b)) => {
            return match comparison {
                Comparison::Includes => items.contains(&b),
                Comparison::Equal => items == [b],
                Comparison::NotEqual => items != [b],
                Comparison::Less
                | Comparison::LessOrEqual
                | Comparison::Greater
                | Comparison::GreaterOrEqual => false,
            };
        }
        // A value of another type than the parameter's.
        (ParamRef::Number(_) | ParamRef::Set(_), Expected::Enum(_) | Expected::Bool(_))
        | (ParamRef::Enum(_), Expected::Number(_) | Expected::Bool(_))
        | (ParamRef::Bool(_), Expected::Number(_) | Expected::Enum(_)) => None,
    };
    let Some(ordering) = ordering else {
        return false;
    };
    let ordered = matches!(actual, ParamRef::Number(_));
    match comparison {
        Comparison::Equal | Comparison::Includes => ordering == Ordering::Equal,
        Comparison::NotEqual => ordering != Ordering::Equal,
        Comparison::Less => ordered && ordering == Ordering::Less,
        Comparison::LessOrEqual => ordered && ordering != Ordering::Greater,
        Comparison::Greater => ordered && ordering == Ordering::Greater,
        Comparison::GreaterOrEqual => ordered && ordering != Ordering::Less,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Comparison::*;

    #[test]
    fn numbers_take_the_six_comparisons() {
        let n = |a: f64, c, b: f64| compare(ParamRef::Number(a), c, Expected::Number(b));
        assert!(n(1.0, Less, 2.0) && n(2.0, LessOrEqual, 2.0) && n(3.0, Greater, 2.0));
        assert!(n(2.0, GreaterOrEqual, 2.0) && n(2.0, Equal, 2.0) && n(1.0, NotEqual, 2.0));
        assert!(!n(2.0, Less, 2.0) && !n(1.0, GreaterOrEqual, 2.0));
        assert!(!n(f64::NAN, NotEqual, 1.0), "no ordering is false");
    }

    #[test]
    fn words_and_yes_no_are_not_ordered() {
        let e = |a, c, b| compare(ParamRef::Enum(a), c, Expected::Enum(b));
        assert!(e(1, Equal, 1) && e(0, NotEqual, 1) && !e(0, Less, 1) && !e(2, Greater, 1));
        let b = |a, c, b| compare(ParamRef::Bool(a), c, Expected::Bool(b));
        assert!(b(true, Equal, true) && b(false, NotEqual, true) && !b(false, Less, true));
    }

    #[test]
    fn sets() {
        let s = |a: &[f64], c, b: f64| compare(ParamRef::Set(a), c, Expected::Number(b));
        assert!(s(&[1.0, 4.0], Includes, 4.0) && !s(&[], Includes, 4.0));
        assert!(s(&[4.0], Equal, 4.0) && !s(&[1.0, 4.0], Equal, 4.0));
        assert!(
            s(&[1.0, 4.0], NotEqual, 4.0) && s(&[], NotEqual, 4.0) && !s(&[4.0], NotEqual, 4.0)
        );
        assert!(!s(&[4.0], Less, 5.0));
    }

    #[test]
    fn mismatched_types_are_false() {
        assert!(!compare(ParamRef::Number(1.0), Equal, Expected::Enum(1)));
        assert!(!compare(
            ParamRef::Bool(true),
            NotEqual,
            Expected::Number(1.0)
        ));
    }
}
