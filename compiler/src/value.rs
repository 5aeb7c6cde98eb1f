//! The syntax of attribute values: numbers, points `(x, y, z)`, yes/no, enumeration words.
//!
//! Each parser returns a precise reason on failure so the checker can say what is wrong and
//! where; the caller owns the span and the diagnostic code.

/// A finite decimal number: optional sign, digits, optional fraction and exponent.
pub fn parse_number(text: &str) -> Result<f64, NumberError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(NumberError::Empty);
    }
    let valid = t
        .bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !valid || !t.bytes().any(|b| b.is_ascii_digit()) {
        return Err(NumberError::NotANumber);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(NumberError::Infinite),
        Err(_) => Err(NumberError::NotANumber),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumberError {
    Empty,
    NotANumber,
    Infinite,
}

impl NumberError {
    pub fn describe(self) -> &'static str {
        match self {
            NumberError::Empty => "the value is empty",
            NumberError::NotANumber => "this is not a decimal number",
            NumberError::Infinite => "this number is too large",
        }
    }
}

/// A positive integer as `repeat times` takes it.
pub fn parse_positive_integer(text: &str) -> Option<u32> {
    let t = text.trim();
    if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    t.parse::<u32>().ok().filter(|&n| n > 0)
}

#[derive(Debug, Clone, PartialEq)]
pub enum PointError {
    /// No surrounding parentheses (or brackets, which D3 used).
    NotParenthesized,
    /// Bracketed as in D3: `[x, y, z]`.
    Brackets,
    /// Wrong number of components.
    Arity(usize),
    /// The component at this index (0-based) with its byte range within the text.
    Component(usize, std::ops::Range<usize>, NumberError),
}

/// Whether `text`, given where a point's value goes, reads as a name (neither a point nor a
/// number): the label meant (TML0311), for the checker and the language server alike.
pub fn reads_as_name(text: &str) -> bool {
    parse_point(text).is_err() && parse_number(text).is_err()
}

/// A point `(x, y, z)`; the byte ranges of the components within `text` are kept for errors.
pub fn parse_point(text: &str) -> Result<[f64; 3], PointError> {
    let lead = text.len() - text.trim_start().len();
    let t = text.trim();
    let inner = if let Some(inner) = t.strip_prefix('(').and_then(|s| s.strip_suffix(')')) {
        inner
    } else if t.starts_with('[') && t.ends_with(']') {
        return Err(PointError::Brackets);
    } else {
        return Err(PointError::NotParenthesized);
    };
    let parts: Vec<&str> = inner.split(',').collect();
    if parts.len() != 3 {
        return Err(PointError::Arity(parts.len()));
    }
    let mut out = [0.0; 3];
    let mut offset = lead + 1;
    for (i, part) in parts.iter().enumerate() {
        let start = offset + (part.len() - part.trim_start().len());
        let end = start + part.trim().len();
        out[i] = parse_number(part).map_err(|e| PointError::Component(i, start..end, e))?;
        offset += part.len() + 1;
    }
    Ok(out)
}

/// `yes` or `no`, any case; `true`/`false` are accepted as the same words.
pub fn parse_yes_no(text: &str) -> Option<bool> {
    match text.trim().to_ascii_lowercase().as_str() {
        "yes" | "true" => Some(true),
        "no" | "false" => Some(false),
        _ => None,
    }
}

/// The index of an enumeration word, matched ignoring case and surrounding space.
pub fn match_enum<S: AsRef<str>>(values: &[S], text: &str) -> Option<usize> {
    let t = text.trim();
    values
        .iter()
        .position(|v| v.as_ref().eq_ignore_ascii_case(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(parse_number(" 1.5 "), Ok(1.5));
        assert_eq!(parse_number("-2e1"), Ok(-20.0));
        assert_eq!(parse_number(""), Err(NumberError::Empty));
        assert_eq!(parse_number("inf"), Err(NumberError::NotANumber));
        assert_eq!(parse_number("nan"), Err(NumberError::NotANumber));
        assert_eq!(parse_number("1e999"), Err(NumberError::Infinite));
        assert_eq!(parse_number("."), Err(NumberError::NotANumber));
    }

    #[test]
    fn points() {
        assert_eq!(parse_point("(3.0,4.0,1.5)"), Ok([3.0, 4.0, 1.5]));
        assert_eq!(parse_point(" ( 1, 0 , -1 ) "), Ok([1.0, 0.0, -1.0]));
        assert_eq!(parse_point("(1, 2)"), Err(PointError::Arity(2)));
        assert_eq!(parse_point("[1, 0, 0]"), Err(PointError::Brackets));
        assert_eq!(parse_point("1, 0, 0"), Err(PointError::NotParenthesized));
        let text = "(1, x, 0)";
        match parse_point(text) {
            Err(PointError::Component(1, range, NumberError::NotANumber)) => {
                assert_eq!(&text[range], "x")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn words() {
        assert_eq!(parse_yes_no("YES"), Some(true));
        assert_eq!(parse_yes_no("maybe"), None);
        assert_eq!(match_enum(&["front", "back"], "FRONT"), Some(0));
        assert_eq!(parse_positive_integer("3"), Some(3));
        assert_eq!(parse_positive_integer("0"), None);
        assert_eq!(parse_positive_integer("-1"), None);
        assert_eq!(parse_positive_integer("2.5"), None);
    }
}
