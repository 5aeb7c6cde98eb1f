//! XML to an element tree that keeps the byte span of every element, attribute name and
//! attribute value.
//!
//! The tree is TML-agnostic: it knows elements and attributes, not tasks. It borrows from the
//! source, lives in two flat arenas (elements, attributes) addressed by index, and links
//! children as first-child / next-sibling so that building it allocates nothing per element.

mod parse;
pub mod tolerant;

pub use parse::{decode, parse};

use crate::span::Span;
use std::borrow::Cow;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ElementId(pub u32);

#[derive(Debug)]
pub struct Document<'a> {
    pub source: &'a str,
    pub elements: Vec<Element<'a>>,
    pub attributes: Vec<Attribute<'a>>,
    pub root: Option<ElementId>,
    /// False when the XML had errors; the tree then holds only what was read before them.
    pub well_formed: bool,
}

#[derive(Debug)]
pub struct Element<'a> {
    pub name: &'a str,
    pub name_span: Span,
    /// From `<` of the start tag to `>` of the end tag (or of the self-closed tag).
    pub span: Span,
    pub start_tag: Span,
    pub self_closing: bool,
    attrs: (u32, u32),
    parent: Link,
    first_child: Link,
    next_sibling: Link,
}

/// An optional element in four bytes (`u32::MAX` is none): elements stay small, and the tree
/// is most of the memory a large mission costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Link(u32);

impl Link {
    const NONE: Link = Link(u32::MAX);

    fn to(id: ElementId) -> Link {
        Link(id.0)
    }

    fn get(self) -> Option<ElementId> {
        (self != Link::NONE).then_some(ElementId(self.0))
    }
}

impl Element<'_> {
    pub fn parent(&self) -> Option<ElementId> {
        self.parent.get()
    }
}

#[derive(Debug)]
pub struct Attribute<'a> {
    pub name: &'a str,
    pub name_span: Span,
    /// The value with character and entity references replaced.
    pub value: Cow<'a, str>,
    /// The raw value between the quotes.
    pub value_span: Span,
}

impl Attribute<'_> {
    /// From the name to the closing quote.
    pub fn span(&self) -> Span {
        self.name_span.to(Span {
            start: self.value_span.start,
            end: self.value_span.end + 1,
        })
    }
}

impl<'a> Document<'a> {
    pub fn element(&self, id: ElementId) -> &Element<'a> {
        &self.elements[id.0 as usize]
    }

    pub fn attributes(&self, id: ElementId) -> &[Attribute<'a>] {
        let (start, end) = self.element(id).attrs;
        &self.attributes[start as usize..end as usize]
    }

    pub fn attribute(&self, id: ElementId, name: &str) -> Option<&Attribute<'a>> {
        self.attributes(id).iter().find(|a| a.name == name)
    }

    pub fn children(&self, id: ElementId) -> Children<'_, 'a> {
        Children {
            doc: self,
            next: self.element(id).first_child.get(),
        }
    }

    pub fn text(&self, span: Span) -> &'a str {
        &self.source[span.range()]
    }
}

pub struct Children<'d, 'a> {
    doc: &'d Document<'a>,
    next: Option<ElementId>,
}

impl Iterator for Children<'_, '_> {
    type Item = ElementId;

    fn next(&mut self) -> Option<ElementId> {
        let id = self.next?;
        self.next = self.doc.element(id).next_sibling.get();
        Some(id)
    }
}
