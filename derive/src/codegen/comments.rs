//! Comments in the generated code. prettyplease prints no `//` comments, so an emitter that
//! names what a block of a kernel's outputs is (a row of A, the coefficients of an equation)
//! puts a marker statement before the output array, and [`insert`] turns marker and array into
//! the array with a comment line before each block, after formatting (one element per line,
//! the layout rustfmt gives an array with comments).

use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// Opens a marker's string; separates its entries, and an entry's output index from its text.
const MARKER: &str = "\u{1}outputs\u{1f}";
const ENTRY: char = '\u{1e}';
const FIELD: char = '\u{1f}';

/// The marker statement for the output array that follows it: `comments` are (index of the
/// first output of a block, its comment), in order.
pub fn marker(comments: &[(usize, String)]) -> TokenStream {
    if comments.is_empty() {
        return TokenStream::new();
    }
    let entries: Vec<String> = comments
        .iter()
        .map(|(i, text)| format!("{i}{FIELD}{text}"))
        .collect();
    let lit = Literal::string(&format!("{MARKER}{}", entries.join(&ENTRY.to_string())));
    quote!(let _ = #lit;)
}

/// The formatted file `text` with every marker and the array after it replaced by the
/// commented array.
pub fn insert(text: &str) -> Result<String, String> {
    let mut out = String::with_capacity(text.len());
    let mut lines = text.lines().peekable();
    while let Some(first) = lines.next() {
        // A long marker may be broken after its `=`.
        let mut line = first.to_string();
        if first.trim() == "let _ ="
            && let Some(rest) = lines.next_if(|l| l.trim_start().starts_with('"'))
        {
            line = format!("{first} {}", rest.trim());
        }
        let line = line.as_str();
        let Some(comments) = comments_of(line)? else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        let indent = &line[..line.len() - line.trim_start().len()];
        let mut statement = String::new();
        for next in lines.by_ref() {
            statement.push_str(next.trim());
            statement.push(' ');
            if next.trim_end().ends_with("];") {
                break;
            }
        }
        let inner = statement
            .trim()
            .strip_prefix("let o = [")
            .and_then(|s| s.strip_suffix("];"))
            .ok_or_else(|| format!("no output array after a comment marker: {statement}"))?;
        out.push_str(&format!("{indent}let o = [\n"));
        let mut pending = comments.iter().peekable();
        for (k, element) in elements(inner).iter().enumerate() {
            while let Some((_, c)) = pending.next_if(|(i, _)| *i == k) {
                out.push_str(&format!("{indent}    // {c}\n"));
            }
            out.push_str(&format!("{indent}    {element},\n"));
        }
        if pending.next().is_some() {
            return Err("a comment marker names an output past the array".into());
        }
        out.push_str(&format!("{indent}];\n"));
    }
    Ok(out)
}

/// The comments of a marker line, `None` for any other line.
fn comments_of(line: &str) -> Result<Option<Vec<(usize, String)>>, String> {
    let Some(lit) = line
        .trim()
        .strip_prefix("let _ = ")
        .and_then(|s| s.strip_suffix(';'))
    else {
        return Ok(None);
    };
    let Ok(lit) = syn::parse_str::<syn::LitStr>(lit) else {
        return Ok(None);
    };
    let value = lit.value();
    let Some(entries) = value.strip_prefix(MARKER) else {
        return Ok(None);
    };
    entries
        .split(ENTRY)
        .map(|e| {
            let (i, text) = e.split_once(FIELD).ok_or("malformed comment marker")?;
            let i = i.parse().map_err(|_| "malformed comment marker")?;
            Ok((i, text.to_string()))
        })
        .collect::<Result<_, String>>()
        .map(Some)
}

/// The elements of an array's text, split at the commas outside brackets.
fn elements(inner: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let (mut depth, mut current) = (0i32, String::new());
    for c in inner.chars() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(current.trim().to_string());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    parts.push(current.trim().to_string());
    parts.retain(|p| !p.is_empty());
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The marker survives formatting and becomes comments before the blocks it names.
    #[test]
    fn marker_becomes_comments_before_the_blocks() {
        let marker = marker(&[(0, "(17b): row 1 of A".into()), (2, "b0".into())]);
        let code = quote! {
            fn f(p: &[f64; 2]) -> [f64; 3] {
                let a = p[0];
                #marker
                let o = [a, -(2.0) * a, p[1]];
                o
            }
        };
        let file: syn::File = syn::parse2(code).expect("parses");
        let text = insert(&prettyplease::unparse(&file)).expect("inserts");
        assert!(
            text.contains(
                "    let o = [\n        // (17b): row 1 of A\n        a,\n        -(2.0) * a,\n        \
                 // b0\n        p[1],\n    ];\n"
            ),
            "{text}"
        );
        syn::parse_file(&text).expect("still parses");
    }
}
