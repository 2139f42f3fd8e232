//! A small namespace-aware XML element tree over quick-xml: the SSP files are parsed into it (with the
//! line and column of every element) and written from it. SSP files are matched by namespace URI and
//! local name, so any prefix a tool chooses works.

// 14 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::{Reader, Writer};

/// One element: namespace URI and local name (for matching), the name as written (for writing),
/// attributes (unescaped values), children and where it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub ns: String,
    pub name: String,
    pub qname: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub line: usize,
    pub column: usize,
}

/// A syntax error: 1-based line and column, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl Element {
    /// A new element to write, `qname` as it will appear (`ssd:System`).
    pub fn new(qname: &str) -> Element {
        let name = qname.rsplit(':').next().unwrap_or(qname).to_owned();
        Element {
            ns: String::new(),
            name,
            qname: qname.to_owned(),
            attrs: Vec::new(),
            children: Vec::new(),
            line: 0,
            column: 0,
        }
    }

    pub fn attr(mut self, name: &str, value: impl Into<String>) -> Element {
        self.attrs.push((name.to_owned(), value.into()));
        self
    }

    pub fn opt_attr(self, name: &str, value: Option<impl Into<String>>) -> Element {
        match value {
            Some(v) => self.attr(name, v),
            None => self,
        }
    }

    pub fn child(mut self, child: Element) -> Element {
        self.children.push(child);
        self
    }

    /// The value of an unqualified attribute.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Children in namespace `ns` with local name `name`.
    pub fn children_named<'e>(
        &'e self,
        ns: &'e str,
        name: &'e str,
    ) -> impl Iterator<Item = &'e Element> + 'e {
        self.children
            .iter()
            .filter(move |c| c.ns == ns && c.name == name)
    }

    pub fn first<'e>(&'e self, ns: &'e str, name: &'e str) -> Option<&'e Element> {
        self.children_named(ns, name).next()
    }
}

fn position(input: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(input.len());
    while !input.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &input[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// Parses a document into its root element. Comments, processing instructions and text are skipped
/// (no SSP element has text content).
pub fn parse(input: &str) -> Result<Element, SyntaxError> {
    let input = input.strip_prefix('\u{feff}').unwrap_or(input);
    let error = |offset: usize, message: String| {
        let (line, column) = position(input, offset);
        SyntaxError {
            line,
            column,
            message,
        }
    };
    let mut reader = Reader::from_str(input);
    // Scopes of namespace declarations, one per open element.
    let mut scopes: Vec<Vec<(String, String)>> = Vec::new();
    let mut stack: Vec<Element> = Vec::new();
    let mut root = None;
    loop {
        let before = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| {
            error(
                reader.error_position() as usize,
                format!("XML syntax error: {e}"),
            )
        })?;
        let (start, empty) = match event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                let Some(element) = stack.pop() else {
                    return Err(error(before, "closing tag without an opening tag".into()));
                };
                let closing = e.name().as_ref().to_string();
                if closing != element.qname {
                    return Err(error(
                        before,
                        format!("</{closing}> closes <{}>", element.qname),
                    ));
                }
                scopes.pop();
                finish(element, &mut stack, &mut root, &error, before)?;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let (line, column) = position(input, before);
        let qname = start.name().as_ref().to_string();
        let mut attrs = Vec::new();
        let mut scope = Vec::new();
        for attribute in start.attributes() {
            let attribute = attribute
                .map_err(|e| error(before, format!("<{qname}>: malformed attribute: {e}")))?;
            let key = attribute.key.as_ref().to_string();
            let value = attribute
                .normalized_value(quick_xml::XmlVersion::default())
                .map_err(|e| error(before, format!("<{qname}>: attribute {key}: {e}")))?
                .into_owned();
            if key == "xmlns" {
                scope.push((String::new(), value));
            } else if let Some(prefix) = key.strip_prefix("xmlns:") {
                scope.push((prefix.to_owned(), value));
            } else {
                attrs.push((key, value));
            }
        }
        scopes.push(scope);
        let (prefix, local) = match qname.split_once(':') {
            Some((p, l)) => (p, l),
            None => ("", qname.as_str()),
        };
        let ns = scopes
            .iter()
            .rev()
            .flat_map(|s| s.iter().rev())
            .find(|(p, _)| p == prefix)
            .map(|(_, uri)| uri.clone());
        let ns = match ns {
            Some(uri) => uri,
            None if prefix.is_empty() => String::new(),
            None => {
                return Err(error(
                    before,
                    format!("<{qname}>: the namespace prefix `{prefix}` is not declared"),
                ))
            }
        };
        let element = Element {
            ns,
            name: local.to_owned(),
            qname: qname.clone(),
            attrs,
            children: Vec::new(),
            line,
            column,
        };
        if empty {
            scopes.pop();
            finish(element, &mut stack, &mut root, &error, before)?;
        } else {
            stack.push(element);
        }
    }
    if let Some(open) = stack.last() {
        return Err(error(
            input.len(),
            format!(
                "unexpected end of file: <{}> (line {}, column {}) is not closed",
                open.qname, open.line, open.column
            ),
        ));
    }
    root.ok_or_else(|| error(input.len(), "no root element: the file is empty".into()))
}

fn finish(
    element: Element,
    stack: &mut [Element],
    root: &mut Option<Element>,
    error: &dyn Fn(usize, String) -> SyntaxError,
    at: usize,
) -> Result<(), SyntaxError> {
    if let Some(parent) = stack.last_mut() {
        parent.children.push(element);
    } else if root.is_some() {
        return Err(error(
            at,
            format!("second root element <{}>", element.qname),
        ));
    } else {
        *root = Some(element);
    }
    Ok(())
}

/// Writes `root` as a UTF-8 document, indented by two spaces.
pub fn write(root: &Element) -> String {
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing to a Vec cannot fail.
    writer
        .write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("writing to memory");
    write_element(&mut writer, root);
    let mut text = String::from_utf8(writer.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

fn write_element(writer: &mut Writer<Vec<u8>>, element: &Element) {
    let mut start = BytesStart::new(element.qname.as_str());
    for (name, value) in &element.attrs {
        start.push_attribute((name.as_str(), value.as_str()));
    }
    if element.children.is_empty() {
        writer
            .write_event(Event::Empty(start))
            .expect("writing to memory");
    } else {
        writer
            .write_event(Event::Start(start))
            .expect("writing to memory");
        for child in &element.children {
            write_element(writer, child);
        }
        writer
            .write_event(Event::End(BytesEnd::new(element.qname.as_str())))
            .expect("writing to memory");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn namespaces_resolve_by_uri_not_prefix() {
        let root = parse(
            "<?xml version=\"1.0\"?>\n<a:R xmlns:a=\"urn:x\" xmlns=\"urn:d\"><a:C n=\"1 &amp; 2\"/><D/></a:R>",
        )
        .unwrap();
        assert_eq!((root.ns.as_str(), root.name.as_str()), ("urn:x", "R"));
        assert_eq!(root.first("urn:x", "C").unwrap().get("n"), Some("1 & 2"));
        assert_eq!(root.first("urn:d", "D").unwrap().line, 2);
    }

    #[test]
    fn syntax_errors_have_positions() {
        let e = parse("<a>\n  <b></a>").unwrap_err();
        assert_eq!(e.line, 2, "{e:?}");
        let e = parse("<p:a/>").unwrap_err();
        assert!(e.message.contains("prefix `p`"), "{e:?}");
        assert!(parse("").unwrap_err().message.contains("empty"));
    }

    #[test]
    fn written_text_parses_back() {
        let tree = Element::new("x:Top")
            .attr("xmlns:x", "urn:x")
            .attr("v", "<\"&'>")
            .child(Element::new("x:Leaf").attr("k", "1"));
        let back = parse(&write(&tree)).unwrap();
        assert_eq!(back.get("v"), Some("<\"&'>"));
        assert_eq!(back.first("urn:x", "Leaf").unwrap().get("k"), Some("1"));
    }
}
