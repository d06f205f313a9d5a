//! Whether a field or mesh file was completely written. A solver killed while writing leaves
//! a file cut short: its last list or dictionary never closes. The check balances braces and
//! parentheses outside comments and strings, skipping the payload of binary lists (whose bytes
//! may look like parentheses).

/// Whether an OpenFOAM field/mesh file is complete: braces and parentheses balance (outside
/// comments and strings, binary list payloads skipped), and at least one dictionary or list
/// was closed at depth 0 after the header.
pub fn field_complete(b: &[u8]) -> bool {
    Scan::new(b).run().is_some()
}

/// The state of one pass over a file.
struct Scan<'a> {
    b: &'a [u8],
    i: usize,
    /// Nesting of `{}` and `()`.
    depth: i64,
    /// Dictionaries and lists closed at depth 0.
    closed_top: usize,
    /// `format binary` in the header.
    binary: bool,
    /// Bytes per element of a plain counted list (points, faceCompactList) of this file.
    plain_elem: Option<usize>,
    last_word: String,
    /// Bytes per element of a pending `List<T>`.
    elem: Option<usize>,
    /// The count just read, before a list's `(`.
    pending_n: Option<usize>,
}

impl<'a> Scan<'a> {
    fn new(b: &'a [u8]) -> Self {
        let head = String::from_utf8_lossy(&b[..b.len().min(2000)]);
        let binary = head.lines().any(|l| {
            let t = l.trim();
            t.starts_with("format") && t.contains("binary")
        });
        Scan {
            b,
            i: 0,
            depth: 0,
            closed_top: 0,
            binary,
            plain_elem: binary_elem_for_plain_list(&head),
            last_word: String::new(),
            elem: None,
            pending_n: None,
        }
    }

    /// `Some(())` when the file is complete.
    fn run(mut self) -> Option<()> {
        while self.i < self.b.len() {
            let rest = &self.b[self.i..];
            if rest.starts_with(b"//") {
                self.skip_line_comment();
                continue;
            }
            if rest.starts_with(b"/*") {
                self.skip_block_comment()?;
                continue;
            }
            match self.b[self.i] {
                b'"' => self.skip_string()?,
                b'{' => self.depth += 1,
                b'(' => {
                    if self.skip_binary_payload()? {
                        continue;
                    }
                    self.depth += 1;
                }
                b'}' | b')' => {
                    self.depth -= 1;
                    if self.depth == 0 {
                        self.closed_top += 1;
                    }
                }
                c if c.is_ascii_whitespace() || c == b';' => {}
                _ => {
                    self.word();
                    continue;
                }
            }
            if self.depth < 0 {
                return None;
            }
            self.i += 1;
        }
        (self.depth == 0 && self.closed_top > 0).then_some(())
    }

    /// `// ...` up to (not including) the newline.
    fn skip_line_comment(&mut self) {
        while self.i < self.b.len() && self.b[self.i] != b'\n' {
            self.i += 1;
        }
    }

    /// `/* ... */`; `None` when it never closes.
    fn skip_block_comment(&mut self) -> Option<()> {
        let k = self.b[self.i + 2..].windows(2).position(|w| w == b"*/")?;
        self.i += k + 4;
        Some(())
    }

    /// From the opening quote to the closing one (left for the caller to step over).
    fn skip_string(&mut self) -> Option<()> {
        self.i += 1;
        while self.i < self.b.len() && self.b[self.i] != b'"' {
            self.i += 1;
        }
        (self.i < self.b.len()).then_some(())
    }

    /// At the `(` of a binary list of known count and element size: step over its payload
    /// and the closing `)` (`Some(true)`); `Some(false)` when this `(` opens no binary
    /// payload; `None` when the payload is cut short.
    fn skip_binary_payload(&mut self) -> Option<bool> {
        let (true, Some(n), Some(sz)) = (self.binary, self.pending_n, self.elem) else {
            return Some(false);
        };
        let end = self.i + 1 + n * sz;
        if end >= self.b.len() || self.b[end] != b')' {
            return None;
        }
        self.i = end + 1;
        self.pending_n = None;
        self.elem = None;
        Some(true)
    }

    /// A word: a count (the size of the list that may follow) or a list type.
    fn word(&mut self) {
        let s = self.i;
        while self.i < self.b.len()
            && !self.b[self.i].is_ascii_whitespace()
            && !b";{}()\"".contains(&self.b[self.i])
        {
            self.i += 1;
        }
        let w = String::from_utf8_lossy(&self.b[s..self.i]).to_string();
        if let Ok(n) = w.parse::<usize>() {
            self.pending_n = Some(n);
            if self.elem.is_none() && self.last_word != "List<" {
                // Plain counted lists (points, faceCompactList) in binary files.
                self.elem = self.plain_elem;
            }
        } else {
            self.pending_n = None;
            self.elem = match w.as_str() {
                "List<scalar>" => Some(8),
                "List<vector>" => Some(24),
                "List<symmTensor>" => Some(48),
                "List<tensor>" => Some(72),
                "List<label>" => Some(4),
                _ => None,
            };
        }
        self.last_word = w;
    }
}

/// Bytes per element of the plain counted lists of a binary file, from its header (the first
/// 2000 bytes): 24 for a `vectorField` (points), else unknown.
fn binary_elem_for_plain_list(head: &str) -> Option<usize> {
    if head.contains("class       vectorField;") || head.contains("class vectorField;") {
        Some(24)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncated_fields_are_detected() {
        let full = "FoamFile\n{\n format ascii;\n class volVectorField;\n}\ninternalField nonuniform List<vector> 2\n(\n(1 2 3)\n(4 5 6)\n)\n;\nboundaryField\n{\n wing { type fixedValue; value uniform (0 0 0); }\n}\n// *** //\n";
        assert!(field_complete(full.as_bytes()));
        let cut = full.find("(4 5").unwrap();
        assert!(!field_complete(&full.as_bytes()[..cut]));
        let cut = full.rfind('}').unwrap();
        assert!(!field_complete(&full.as_bytes()[..cut]));
        // Binary payload with bytes that look like parentheses.
        let mut b = b"FoamFile\n{\n format binary;\n class volScalarField;\n}\ninternalField nonuniform List<scalar> 2(".to_vec();
        b.extend_from_slice(&[b'('; 16]);
        b.extend_from_slice(b");\nboundaryField\n{\n}\n");
        assert!(field_complete(&b));
        assert!(!field_complete(&b[..b.len() - 30]));
    }
}
