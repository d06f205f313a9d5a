//! The line and column of a field path in YAML text, for errors found after parsing.

/// Find the line and column of a field path like `aero[1].lift_slope` in YAML text, by
/// walking the parser's events. Used to locate errors found after deserialization.
/// Where the walk stands: inside a mapping (with the current key, or waiting for one) or a
/// sequence (at an item index).
enum Frame {
    Map {
        key: Option<String>,
        expecting_key: bool,
    },
    Seq {
        index: usize,
    },
}

/// The field path of the walk's position, e.g. `aero[1].lift_slope`.
fn path_of(stack: &[Frame]) -> String {
    let mut s = String::new();
    for f in stack {
        match f {
            Frame::Map { key: Some(k), .. } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Frame::Map { key: None, .. } => {}
            Frame::Seq { index } => s.push_str(&format!("[{index}]")),
        }
    }
    s
}

/// After a value: a mapping waits for its next key, a sequence moves to its next item.
fn after_value(stack: &mut [Frame]) {
    match stack.last_mut() {
        Some(Frame::Map { expecting_key, .. }) => *expecting_key = true,
        Some(Frame::Seq { index }) => *index += 1,
        None => {}
    }
}

pub(super) fn locate(text: &str, field: &str) -> (Option<u64>, Option<u64>) {
    use serde_saphyr::granit_parser::{Event, Parser};

    let want = field.to_string();
    let mut stack: Vec<Frame> = Vec::new();
    let mut parser = Parser::new_from_str(text);
    let current = |stack: &[Frame]| path_of(stack);
    // A node (scalar or collection start) that is a value completes a path.
    let mut best: (Option<u64>, Option<u64>) = (None, None);
    while let Some(Ok((event, span))) = parser.next_event() {
        let line = span.start.line() as u64;
        let col = span.start.col() as u64 + 1;
        let is_node_start = matches!(
            event,
            Event::Scalar { .. } | Event::MappingStart { .. } | Event::SequenceStart { .. }
        );
        if is_node_start {
            // Is this node a map key?
            if let Some(Frame::Map {
                expecting_key: true,
                ..
            }) = stack.last()
                && let Event::Scalar { value, .. } = &event
            {
                let name = value.to_string();
                if let Some(Frame::Map { key, expecting_key }) = stack.last_mut() {
                    *key = Some(name);
                    *expecting_key = false;
                }
                let path = current(&stack);
                if path == want {
                    best = (Some(line), Some(col));
                }
                continue;
            }
            // It is a value (of a map entry or a sequence item).
            if let Some(Frame::Seq { .. }) = stack.last() {
                let path = current(&stack);
                if path == want {
                    return (Some(line), Some(col));
                }
            }
            if let Some(Frame::Map { .. }) = stack.last() {
                let path = current(&stack);
                if path == want {
                    return (Some(line), Some(col));
                }
            }
            match event {
                Event::MappingStart { .. } => stack.push(Frame::Map {
                    key: None,
                    expecting_key: true,
                }),
                Event::SequenceStart { .. } => stack.push(Frame::Seq { index: 0 }),
                _ => after_value(&mut stack),
            }
        } else if matches!(event, Event::MappingEnd { .. } | Event::SequenceEnd { .. }) {
            stack.pop();
            after_value(&mut stack);
        }
    }
    best
}
