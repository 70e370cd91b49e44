//! Tokens of the expression language, each with its byte offset in the source (for error
//! messages that point at the offending character).

use super::error::ExprError;

/// One token.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    Num(f64),
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    /// `^` or `**`.
    Caret,
    LParen,
    RParen,
    Comma,
    End,
}

/// A token and where it starts (byte offset into the source).
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub pos: usize,
}

/// Splits `src` into tokens; the last one is always [`Tok::End`] at `src.len()`.
pub fn tokenize(src: &str) -> Result<Vec<Token>, ExprError> {
    let bytes = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        let simple = match c {
            b' ' | b'\t' | b'\n' | b'\r' => {
                i += 1;
                continue;
            }
            b'+' => Some(Tok::Plus),
            b'-' => Some(Tok::Minus),
            b'*' if bytes.get(i + 1) == Some(&b'*') => {
                i += 1;
                Some(Tok::Caret)
            }
            b'*' => Some(Tok::Star),
            b'/' => Some(Tok::Slash),
            b'^' => Some(Tok::Caret),
            b'(' => Some(Tok::LParen),
            b')' => Some(Tok::RParen),
            b',' => Some(Tok::Comma),
            _ => None,
        };
        if let Some(tok) = simple {
            i += 1;
            out.push(Token { tok, pos: start });
            continue;
        }
        if c.is_ascii_digit() || c == b'.' {
            i = scan_number(bytes, i);
            let text = &src[start..i];
            let v: f64 = text
                .parse()
                .map_err(|_| ExprError::new(src, start, format!("malformed number {text:?}")))?;
            out.push(Token {
                tok: Tok::Num(v),
                pos: start,
            });
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push(Token {
                tok: Tok::Ident(src[start..i].to_string()),
                pos: start,
            });
            continue;
        }
        let ch = src[start..].chars().next().unwrap_or('?');
        return Err(ExprError::new(
            src,
            start,
            format!("unexpected character {ch:?} (allowed: numbers, names, + - * / ^ ( ) ,)"),
        ));
    }
    out.push(Token {
        tok: Tok::End,
        pos: src.len(),
    });
    Ok(out)
}

/// End of the number starting at `i`: digits, an optional fraction, an optional exponent
/// (`1`, `1.5`, `.5`, `2.`, `1e-3`, `1.5E+2`). An `e` not followed by digits is left out.
fn scan_number(b: &[u8], mut i: usize) -> usize {
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    i = digits(i);
    if i < b.len() && b[i] == b'.' {
        i = digits(i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            i = digits(j);
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_operators() {
        let t = tokenize("1e-3*x1**2 + .5").unwrap();
        let toks: Vec<_> = t.iter().map(|t| t.tok.clone()).collect();
        assert_eq!(
            toks,
            vec![
                Tok::Num(1e-3),
                Tok::Star,
                Tok::Ident("x1".into()),
                Tok::Caret,
                Tok::Num(2.0),
                Tok::Plus,
                Tok::Num(0.5),
                Tok::End
            ]
        );
        assert_eq!(t[2].pos, 5);
        assert!(tokenize("1 $ 2").unwrap_err().pos == 2);
        // "1..2" lexes as 1. and .2; the parser then rejects two numbers in a row.
        assert_eq!(tokenize("1..2").unwrap().len(), 3);
    }
}
