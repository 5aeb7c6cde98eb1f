//! The layout a file already has, for tools that insert lines into it (the quick fixes) and
//! want them to look like their neighbours, whether or not the file is formatted.

/// The white space (spaces and tabs) that starts the line holding byte `offset`. An offset past
/// the end is taken as the end, one inside a character as that character's start.
pub fn indent_at(text: &str, offset: usize) -> &str {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[start..];
    let end = line
        .find(|c: char| c != ' ' && c != '\t')
        .unwrap_or(line.len());
    &line[..end]
}

/// The file's unit of indentation: the step by which a line that starts with a tag is most
/// often indented more than the line before it (ties to the first seen); two spaces, the
/// canonical unit, when no line is.
pub fn indent_unit(text: &str) -> &str {
    // A handful of distinct steps at most in any real file; each found once per line.
    let mut steps: Vec<(&str, usize)> = Vec::new();
    let mut previous: Option<&str> = None;
    for line in text.lines() {
        let body = line.trim_start_matches([' ', '\t']);
        if body.is_empty() {
            continue;
        }
        let indent = &line[..line.len() - body.len()];
        if body.starts_with('<')
            && let Some(step) = previous.and_then(|p| indent.strip_prefix(p))
            && !step.is_empty()
            && (step.bytes().all(|b| b == b' ') || step.bytes().all(|b| b == b'\t'))
        {
            match steps.iter().position(|(s, _)| *s == step) {
                Some(i) => steps[i].1 += 1,
                None if steps.len() < 16 => steps.push((step, 1)),
                None => {}
            }
        }
        previous = Some(indent);
    }
    let mut best: Option<(&str, usize)> = None;
    for &(step, n) in &steps {
        if best.is_none_or(|(_, m)| n > m) {
            best = Some((step, n));
        }
    }
    best.map_or(super::print::INDENT, |(step, _)| step)
}

/// The line break the file uses: the one that ends its first line (`"\r\n"` or `"\n"`), as
/// rustfmt's `newline_style = "Auto"` decides; `"\n"` for a file of one line.
pub fn line_ending(text: &str) -> &'static str {
    match text.find('\n') {
        Some(i) if text[..i].ends_with('\r') => "\r\n",
        _ => "\n",
    }
}
