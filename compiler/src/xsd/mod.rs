//! An XML Schema (XSD 1.0) of TML generated from a vehicle profile (`tmlc schema`,
//! `docs/schema.md`), so that generic XML editors validate and complete missions too.
//!
//! The schema is held to one rule: everything `tmlc` checks without an error validates, and of
//! the errors, every one that an XSD 1.0 content model or simple type can say is refused. So
//! what the checker only warns about validates: D0 forms (`<behavior>`, `<ending>`, `HOVER`,
//! `less`), names that differ only in case, `_` or spaces (`Take_Off`), children out of the
//! canonical order, arguments after a self-closed `<action/>`, events without a condition.
//! Completion offers the current spellings (canonical names and aliases), each documented from
//! the profile; the other spellings the checker accepts validate through a pattern member of
//! the same union type, one pattern per spelling that matches exactly the texts the checker's
//! name lookup (`profile::names_fold`) takes for it.
//!
//! What XSD 1.0 cannot say stays with the compiler: anything that depends on another
//! attribute's value (arguments by action, values by parameter, `task` of JUMP_TO_TASK, the
//! three forms of a condition), task references and memory labels. [`ENFORCED`], [`XML_LEVEL`]
//! and [`PARTLY_ENFORCED`] list what it refuses; `tests/schema.rs` holds it to them and to the
//! checker. The schema is stricter than the checker in two places only: elements inside the
//! elements `check::schema` gives no children (which the checker does not look into), and XML
//! that quick-xml lets pass but XML 1.0 refuses (`<` in an attribute value).
//!
//! The output depends on the profile alone (same profile, same bytes); in attribute values every
//! character outside printable ASCII is a character reference.

mod pattern;
mod structure;
mod values;
mod vocabulary;
mod write;

use crate::codes::{self, Code};
use crate::profile::Profile;
use write::Xsd;

/// The layout of the generated schema; raised when its types or structure change.
pub const FORMAT: u32 = 1;

/// Error codes the schema refuses in every form: no mission that draws one validates.
pub const ENFORCED: &[Code] = &[
    codes::ROOT_NOT_MISSION,
    codes::DIALECT_D2,
    codes::DIALECT_D3,
    codes::UNKNOWN_ELEMENT,
    codes::MISPLACED_ELEMENT,
    codes::SEVERAL_ACTIONS,
    codes::EMPTY_TASK,
    codes::ACTION_AND_SUBTASKS,
    codes::DUPLICATE_ELEMENT,
    codes::NO_TASKS,
    codes::NO_TERMINATION,
    codes::EMPTY_VALUE,
    codes::UNKNOWN_ACTION,
    codes::UNKNOWN_SKILL,
    codes::UNKNOWN_PARAMETER,
    codes::UNKNOWN_COMPARISON,
    codes::UNKNOWN_MODE,
    codes::CURRENT_TASK_IN_TASK,
    codes::INVALID_REPEAT,
];

/// Error codes of files that are not well-formed XML 1.0: every XML parser refuses them, so no
/// schema validator passes them either.
pub const XML_LEVEL: &[Code] = &[
    codes::XML_SYNTAX,
    codes::UNEXPECTED_EOF,
    codes::UNKNOWN_ENTITY,
    codes::EMPTY_DOCUMENT,
    codes::DUPLICATE_ATTRIBUTE,
    codes::CONTENT_AFTER_ROOT,
    codes::MISMATCHED_END_TAG,
];

/// Error codes the schema refuses in some forms only, with the forms it refuses.
pub const PARTLY_ENFORCED: &[(Code, &str)] = &[
    (
        codes::INVALID_UTF8,
        "a file without an encoding declaration (one that declares another encoding is read in it)",
    ),
    (
        codes::UNEXPECTED_TEXT,
        "text and CDATA sections, except white space written as character references, or as a \
         CDATA section inside an element without children",
    ),
    (
        codes::TOO_MANY,
        "more attributes than the limit, unless most are namespace declarations (any element \
         has at most six attributes of its own)",
    ),
    (
        codes::UNKNOWN_ATTRIBUTE,
        "every attribute an element does not have, except namespace declarations (`xmlns`, \
         `xmlns:p`) and the `xsi:` attributes of XML Schema instances, which a validator reads \
         itself and tmlc ignores (`xsi:noNamespaceSchemaLocation` points an editor at the schema)",
    ),
    (
        codes::MISSING_ATTRIBUTE,
        "the required attributes of each element, and `ending step=\"JUMP_TO_TASK\"` (which can \
         have no `task`); not `task` of `termination mode=\"JUMP_TO_TASK\"` nor the `comparison` \
         and `value` a condition's form needs",
    ),
    (
        codes::STRAY_ARGUMENT,
        "an `<argument>` that does not directly follow an `<action>` (or its other arguments); \
         not one after an `<action>` closed with `</action>`, which only the compiler tells from \
         `<action/>`",
    ),
    (
        codes::UNKNOWN_ARGUMENT,
        "an argument name that no action of the profile takes",
    ),
    (
        codes::DUPLICATE_ARGUMENT,
        "the same spelling twice in one action; not two spellings (an alias, another case) of \
         one argument",
    ),
    (
        codes::KNOWN_ON_PARAMETER,
        "`known` on a name that is no parameter of the profile (the label the author meant)",
    ),
];

/// The schema for `profile`.
pub fn generate(profile: &Profile) -> String {
    let mut x = Xsd::new();
    x.comment(&[
        format!(
            "An XML Schema (XSD 1.0) of TML for the vehicle profile \"{}\".",
            profile.name
        ),
        format!(
            "Written by `tmlc schema` {} (schema format {FORMAT}): regenerate it, do not edit it.",
            env!("CARGO_PKG_VERSION")
        ),
        "It validates every mission tmlc checks without an error, and refuses the errors an XSD"
            .to_string(),
        "can say (structure, names from the profile); the rest only tmlc checks: docs/schema.md."
            .to_string(),
    ]);
    x.open(
        "xs:schema",
        &[
            ("xmlns:xs", "http://www.w3.org/2001/XMLSchema"),
            ("elementFormDefault", "unqualified"),
            ("attributeFormDefault", "unqualified"),
            (
                "version",
                &format!("tml-{FORMAT} {}", sanitize_token(&profile.name)),
            ),
        ],
    );
    let mut about = format!("TML missions for the vehicle profile `{}`", profile.name);
    if !profile.description.trim().is_empty() {
        about.push_str(": ");
        about.push_str(profile.description.trim());
    }
    about.push_str(
        ". Generated by `tmlc schema -o tml.xsd` (`--profile FILE` for another vehicle).",
    );
    x.doc(&about);

    x.blank();
    x.open("xs:element", &[("name", "mission"), ("type", "Mission")]);
    x.doc(
        "The root: a mission. Children: mission-wide <skill>s, one or more <task>s run in \
         sequence, at most one <event_handling>.",
    );
    x.close("xs:element");

    structure::elements(&mut x);
    structure::content_models(&mut x);
    vocabulary::names(&mut x, profile);
    values::values(&mut x);

    x.close("xs:schema");
    x.finish()
}

/// The profile name as one token for the `version` attribute.
fn sanitize_token(text: &str) -> String {
    let token: String = text
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if token.is_empty() {
        "unnamed".to_string()
    } else {
        token
    }
}

#[cfg(test)]
mod tests {
    use super::structure::EVENT_ONLY_CONDITION_ATTRIBUTES;
    use super::*;
    use crate::check::schema::ELEMENTS;
    use std::collections::BTreeSet;

    /// The content models and attributes of the generated schema, read back, are the table's:
    /// a child or an attribute added to `check::schema::ELEMENTS` fails here until the schema
    /// takes it.
    #[test]
    fn every_element_takes_the_children_and_attributes_of_the_table() {
        use crate::syntax::{self, Document, ElementId};
        use std::collections::BTreeMap;
        let text = generate(&Profile::builtin());
        let (doc, diagnostics) = syntax::parse(&text, &crate::limits::InputLimits::default());
        assert!(doc.well_formed, "{diagnostics:?}");
        let attr = |el: ElementId, name: &str| {
            doc.attribute(el, name)
                .map(|a| a.value.to_string())
                .unwrap_or_default()
        };
        let root = doc.root.expect("a root");
        let top: Vec<ElementId> = doc.children(root).collect();
        let named = |kind: &str| -> BTreeMap<String, ElementId> {
            top.iter()
                .filter(|&&e| doc.element(e).name == kind)
                .map(|&e| (attr(e, "name"), e))
                .collect()
        };
        let groups = named("xs:group");
        let types = named("xs:complexType");
        // Element names reachable from `el` through particles and group references, with the
        // element declarations (name, type) met on the way.
        fn reach(
            doc: &Document,
            el: ElementId,
            groups: &BTreeMap<String, ElementId>,
            out: &mut BTreeSet<(String, String)>,
        ) {
            for child in doc.children(el) {
                let attr = |name: &str| {
                    doc.attribute(child, name)
                        .map(|a| a.value.to_string())
                        .unwrap_or_default()
                };
                match doc.element(child).name {
                    "xs:element" => {
                        out.insert((attr("name"), attr("type")));
                    }
                    "xs:group" => reach(doc, groups[&attr("ref")], groups, out),
                    "xs:sequence" | "xs:choice" => reach(doc, child, groups, out),
                    _ => {}
                }
            }
        }
        let mut declared: BTreeSet<(String, String)> = BTreeSet::new();
        for &group in groups.values() {
            reach(&doc, group, &groups, &mut declared);
        }
        declared.insert(("mission".to_string(), "Mission".to_string()));
        fn attributes(doc: &Document, el: ElementId, out: &mut Vec<(String, bool)>) {
            for child in doc.children(el) {
                if doc.element(child).name == "xs:attribute" {
                    let get = |n: &str| doc.attribute(child, n).map(|a| a.value.to_string());
                    out.push((
                        get("name").unwrap_or_default(),
                        get("use").as_deref() == Some("required"),
                    ));
                } else {
                    attributes(doc, child, out);
                }
            }
        }
        for spec in ELEMENTS {
            let types_of: Vec<&String> = declared
                .iter()
                .filter(|(name, _)| name == spec.name)
                .map(|(_, ty)| ty)
                .collect();
            assert!(!types_of.is_empty(), "<{}> is declared", spec.name);
            for ty in types_of {
                let mut children = BTreeSet::new();
                reach(&doc, types[ty], &groups, &mut children);
                let children: BTreeSet<&str> = children.iter().map(|(n, _)| n.as_str()).collect();
                let expected: BTreeSet<&str> = spec.children.iter().copied().collect();
                assert_eq!(children, expected, "children of <{}> ({ty})", spec.name);
                let mut found = Vec::new();
                attributes(&doc, types[ty], &mut found);
                let expected: Vec<(String, bool)> = spec
                    .attributes
                    .iter()
                    .filter(|a| {
                        ty != "TaskCondition" || !EVENT_ONLY_CONDITION_ATTRIBUTES.contains(a)
                    })
                    .map(|a| (a.to_string(), spec.required.contains(a)))
                    .collect();
                assert_eq!(found, expected, "attributes of <{}> ({ty})", spec.name);
            }
        }
    }

    #[test]
    fn the_schema_is_deterministic_and_names_its_profile() {
        let profile = Profile::builtin();
        let a = generate(&profile);
        assert_eq!(a, generate(&profile));
        assert!(a.contains("aerostack-default"));
        assert!(a.contains(env!("CARGO_PKG_VERSION")));
    }
}
