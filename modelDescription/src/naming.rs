//! `variableNamingConvention="structured"`: the grammar of FMI 2.0 §2.2.9.
//!
//! ```text
//! name            = identifier | "der(" identifier ["," unsignedInteger] ")"
//! identifier      = B-name [arrayIndices] {"." B-name [arrayIndices]}
//! B-name          = nondigit {digit | nondigit} | Q-name
//! nondigit        = "_" | "a".."z" | "A".."Z"
//! Q-name          = "'" (Q-char | escape) {Q-char | escape} "'"
//! Q-char          = nondigit | digit | one of  ! # $ % & ( ) * + , - . / : ; < > = ? @ [ ] ^ { } | ~ and space
//! escape          = "\'" | "\"" | "\?" | "\\" | "\a" | "\b" | "\f" | "\n" | "\r" | "\t" | "\v"
//! arrayIndices    = "[" unsignedInteger {"," unsignedInteger} "]"
//! unsignedInteger = digit {digit}
//! ```

/// Whether `name` is a legal variable name under the structured naming convention,
/// e.g. `eta[1]`, `thruster_position[8,3]`, `a.b[2].c`, `der(x)`, `der(x,2)`, `'#1 odd'`.
pub fn is_structured_name(name: &str) -> bool {
    let mut p = Parser {
        s: name.as_bytes(),
        i: 0,
    };
    let ok = if name.starts_with("der(") {
        p.i = 4;
        p.identifier() && (!p.eat(b',') || p.unsigned()) && p.eat(b')')
    } else {
        p.identifier()
    };
    ok && p.i == p.s.len()
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    fn identifier(&mut self) -> bool {
        loop {
            if !self.b_name() {
                return false;
            }
            if self.peek() == Some(b'[') && !self.array_indices() {
                return false;
            }
            if !self.eat(b'.') {
                return true;
            }
        }
    }

    fn b_name(&mut self) -> bool {
        match self.peek() {
            Some(b'\'') => self.q_name(),
            Some(c) if is_nondigit(c) => {
                while self
                    .peek()
                    .is_some_and(|c| is_nondigit(c) || c.is_ascii_digit())
                {
                    self.i += 1;
                }
                true
            }
            _ => false,
        }
    }

    fn q_name(&mut self) -> bool {
        self.i += 1; // opening quote
        let start = self.i;
        loop {
            match self.peek() {
                Some(b'\'') if self.i > start => {
                    self.i += 1;
                    return true;
                }
                Some(b'\\') => {
                    self.i += 1;
                    match self.peek() {
                        Some(
                            b'\'' | b'"' | b'?' | b'\\' | b'a' | b'b' | b'f' | b'n' | b'r' | b't'
                            | b'v',
                        ) => self.i += 1,
                        _ => return false,
                    }
                }
                Some(c) if is_q_char(c) => self.i += 1,
                _ => return false,
            }
        }
    }

    fn array_indices(&mut self) -> bool {
        self.i += 1; // '['
        loop {
            if !self.unsigned() {
                return false;
            }
            if self.eat(b']') {
                return true;
            }
            if !self.eat(b',') {
                return false;
            }
        }
    }

    fn unsigned(&mut self) -> bool {
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.i += 1;
        }
        self.i > start
    }
}

fn is_nondigit(c: u8) -> bool {
    c == b'_' || c.is_ascii_alphabetic()
}

fn is_q_char(c: u8) -> bool {
    is_nondigit(c) || c.is_ascii_digit() || b"!#$%&()*+,-./:;<>=?@[]^{}|~ ".contains(&c)
}

#[cfg(test)]
mod tests {
    use super::is_structured_name;

    #[test]
    fn legal_names() {
        for n in [
            "x",
            "_a1",
            "eta[1]",
            "thruster_position[8,3]",
            "a.b[2].c",
            "der(x)",
            "der(a.b[3],2)",
            "'#1 odd name'",
            r"'it\'s'",
            "a.'q'.b",
        ] {
            assert!(is_structured_name(n), "{n} should be legal");
        }
    }

    #[test]
    fn illegal_names() {
        for n in [
            "", "1x", "eta[]", "eta[1", "eta[1,]", "eta[a]", "a..b", "a.", "der(x", "der()",
            "der(x,)", "''", "'open", r"'\x'", "a b", "eta[ 1]", "x-y", "der(x)y", "ä",
        ] {
            assert!(!is_structured_name(n), "{n:?} should be illegal");
        }
    }
}
