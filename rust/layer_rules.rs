//! The crate's layer rule, checked on its own sources.
//!
//! Every file under `rust/` belongs to a group, its first path component (`model/plant.rs`
//! is in `model`, `error.rs` in `error`), and every group has a layer in [`LAYERS`]. A file
//! may name only files of its own group or of groups on lower layers, and the references
//! between files must not form a cycle. A reference is a `use` item (nested braces, `self`,
//! globs and aliases included) or an inline path that starts with `crate::`, `super::`,
//! `self::` or a child module's name; it names the file of the deepest module on its path
//! (so a re-export in a folder's `mod.rs` is a reference from that `mod.rs` to its child).
//! Comments, string and character literals and `pub(in …)` visibilities are skipped.
//! The crate root (`lib.rs`, and this file) may name anything; nothing may name the root.
//! Also checked: no `#[path]` attributes, and `pyo3`/`numpy` only inside `py/`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Groups and their layers, lowest first. A group listed here need not exist yet (room
/// for modules being added); a file in a group missing from this table is an error.
const LAYERS: &[(&str, u32)] = &[
    ("error", 0),
    ("num", 0),
    ("expr", 1),
    ("fuzzy", 1),
    ("control", 1),
    ("model", 2),
    ("integrate", 3),
    ("analysis", 3),
    ("run", 4),
    ("py", 5),
];

/// Files of the crate root, above every layer.
const ROOT_FILES: &[&str] = &["lib.rs", "layer_rules.rs"];

/// The only group that may use the Python bindings.
const PYTHON_GROUP: &str = "py";

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Path,
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Other(char),
}

/// Splits Rust source into the tokens that matter here, with 1-based line numbers; drops
/// whitespace, comments (nested block comments too), string, byte-string, raw-string and
/// character literals, and keeps lifetimes as plain identifiers.
fn tokenize(src: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = src.chars().collect();
    let (mut i, mut line, mut out) = (0, 1, Vec::new());
    let at = |k: usize| c.get(k).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if i >= c.len() {
                    break;
                } else if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(c[i] == '\n');
                    i += 1;
                }
            }
        } else if let Some(end) = string_end(&c, i) {
            line += c[i..end].iter().filter(|&&x| x == '\n').count();
            i = end;
        } else if ch == '\'' {
            // A character literal ('x', '\n', '\u{..}'), else a lifetime's tick.
            if at(i + 1) == '\\' {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3;
            } else {
                i += 1;
            }
        } else if ch.is_alphanumeric() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push((Tok::Ident(c[start..i].iter().collect()), line));
        } else {
            let (tok, len) = match (ch, at(i + 1)) {
                (':', ':') => (Tok::Path, 2),
                ('{', _) => (Tok::Open, 1),
                ('}', _) => (Tok::Close, 1),
                (',', _) => (Tok::Comma, 1),
                (';', _) => (Tok::Semi, 1),
                ('*', _) => (Tok::Star, 1),
                _ => (Tok::Other(ch), 1),
            };
            out.push((tok, line));
            i += len;
        }
    }
    out
}

/// If a string literal (`"…"`, `b"…"`, `r#"…"#`, `br"…"`) starts at `i`, the index just
/// past it.
fn string_end(c: &[char], i: usize) -> Option<usize> {
    let at = |k: usize| c.get(k).copied().unwrap_or('\0');
    // A prefix letter only starts a literal at the beginning of a token.
    if i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_') {
        return None;
    }
    let mut j = i;
    if at(j) == 'b' {
        j += 1;
    }
    if at(j) == 'r' && (at(j + 1) == '"' || at(j + 1) == '#') {
        let mut hashes = 0;
        j += 1;
        while at(j) == '#' {
            hashes += 1;
            j += 1;
        }
        if at(j) != '"' {
            return None;
        }
        j += 1;
        while j < c.len() {
            if c[j] == '"' && (1..=hashes).all(|h| at(j + h) == '#') {
                return Some(j + 1 + hashes);
            }
            j += 1;
        }
        return Some(c.len());
    }
    if at(j) != '"' {
        return None;
    }
    j += 1;
    while j < c.len() && c[j] != '"' {
        j += if c[j] == '\\' { 2 } else { 1 };
    }
    Some((j + 1).min(c.len()))
}

/// The module path of a file (`model/plant.rs` → `model::plant`, `x/mod.rs` → `x`).
fn module_of(file: &str) -> Vec<String> {
    let stem = file.strip_suffix(".rs").unwrap_or(file);
    let mut parts: Vec<String> = stem.split('/').map(str::to_owned).collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// Expands the `use` tree starting at `toks[*i]` (just after `use`) into full paths.
fn use_paths(
    toks: &[(Tok, usize)],
    i: &mut usize,
    prefix: Vec<String>,
    out: &mut Vec<Vec<String>>,
) {
    let mut path = prefix;
    while *i < toks.len() {
        match &toks[*i].0 {
            Tok::Ident(s) if s == "as" => *i += 2,
            Tok::Ident(s) => {
                path.push(s.clone());
                *i += 1;
            }
            Tok::Path => *i += 1,
            Tok::Star => {
                *i += 1;
                out.push(path.clone());
            }
            Tok::Open => {
                *i += 1;
                while *i < toks.len() && toks[*i].0 != Tok::Close {
                    if toks[*i].0 == Tok::Comma {
                        *i += 1;
                    } else {
                        use_paths(toks, i, path.clone(), out);
                    }
                }
                *i += 1;
                return;
            }
            _ => break,
        }
    }
    if path.last().map(String::as_str) == Some("self") {
        path.pop();
    }
    out.push(path);
}

/// One reference found in a file: the path as written and its line.
struct Reference {
    path: Vec<String>,
    module: Vec<String>,
    line: usize,
}

/// Every `use` path and inline module path in `src`, each with the module it is written in
/// (the file's module, extended by any inline `mod name { … }` around it).
fn references(src: &str, file_module: &[String]) -> (Vec<Reference>, Vec<usize>) {
    let toks = tokenize(src);
    let mut module = file_module.to_vec();
    // Brace depths at which the inline modules now open were opened.
    let (mut open_mods, mut depth) = (Vec::<usize>::new(), 0usize);
    let (mut refs, mut path_attrs) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < toks.len() {
        let ident = |k: usize| match toks.get(k) {
            Some((Tok::Ident(s), _)) => Some(s.as_str()),
            _ => None,
        };
        let line = toks[i].1;
        match &toks[i].0 {
            Tok::Open => depth += 1,
            Tok::Close => {
                depth = depth.saturating_sub(1);
                if open_mods.last() == Some(&depth) {
                    open_mods.pop();
                    module.pop();
                }
            }
            Tok::Other('#') if ident(i + 2) == Some("path") => path_attrs.push(line),
            Tok::Ident(s) if s == "mod" && toks.get(i + 2).map(|t| &t.0) == Some(&Tok::Open) => {
                if let Some(name) = ident(i + 1) {
                    module.push(name.to_owned());
                    open_mods.push(depth);
                    depth += 1;
                    i += 3;
                    continue;
                }
            }
            Tok::Ident(s) if s == "use" => {
                let (mut j, mut paths) = (i + 1, Vec::new());
                use_paths(&toks, &mut j, Vec::new(), &mut paths);
                refs.extend(paths.into_iter().map(|path| Reference {
                    path,
                    module: module.clone(),
                    line,
                }));
                i = j;
                continue;
            }
            Tok::Ident(first) => {
                let starts = i == 0 || toks[i - 1].0 != Tok::Path;
                let after_in = i > 0 && ident(i - 1) == Some("in");
                if starts && !after_in && toks.get(i + 1).map(|t| &t.0) == Some(&Tok::Path) {
                    let mut path = vec![first.clone()];
                    let mut j = i + 1;
                    while toks.get(j).map(|t| &t.0) == Some(&Tok::Path) {
                        match ident(j + 1) {
                            Some(s) => path.push(s.to_owned()),
                            None => break,
                        }
                        j += 2;
                    }
                    refs.push(Reference {
                        path,
                        module: module.clone(),
                        line,
                    });
                    i = j;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    (refs, path_attrs)
}

/// The file a path names, if it names one of this crate's modules: the file of the deepest
/// module on the path. Paths into other crates, local aliases and inline modules resolve
/// to `None` (an alias's own `use` item is already a reference).
fn resolve(r: &Reference, files: &BTreeMap<Vec<String>, String>) -> Option<String> {
    let mut segs = r.path.iter().map(String::as_str).peekable();
    let mut full: Vec<String> = match *segs.peek()? {
        "crate" => {
            segs.next();
            Vec::new()
        }
        "self" => {
            segs.next();
            r.module.clone()
        }
        "super" => {
            let mut m = r.module.clone();
            while segs.peek() == Some(&"super") {
                segs.next();
                m.pop()?;
            }
            m
        }
        child => {
            let mut m = r.module.clone();
            m.push(child.to_owned());
            if !files.contains_key(&m) {
                return None;
            }
            r.module.clone()
        }
    };
    full.extend(segs.map(str::to_owned));
    (0..=full.len())
        .rev()
        .find_map(|k| files.get(&full[..k]))
        .cloned()
}

fn group_of(file: &str) -> &str {
    file.split('/')
        .next()
        .unwrap_or(file)
        .trim_end_matches(".rs")
}

fn layer_of(group: &str) -> Option<u32> {
    LAYERS.iter().find(|(g, _)| *g == group).map(|&(_, l)| l)
}

/// The file-level reference graph: `file -> {(target, line, path)}`, self-references
/// dropped, plus the violations found while building it.
type Graph = BTreeMap<String, Vec<(String, usize, String)>>;

fn graph(sources: &[(String, String)]) -> (Graph, Vec<String>) {
    let files: BTreeMap<Vec<String>, String> = sources
        .iter()
        .map(|(f, _)| (module_of(f), f.clone()))
        .collect();
    let (mut g, mut errors) = (Graph::new(), Vec::new());
    for (file, src) in sources {
        let (refs, path_attrs) = references(src, &module_of(file));
        for line in path_attrs {
            errors.push(format!(
                "{file}:{line}: #[path] attribute (keep tests in the folder)"
            ));
        }
        let edges = g.entry(file.clone()).or_default();
        for r in &refs {
            let Some(target) = resolve(r, &files) else {
                continue;
            };
            if target != *file {
                edges.push((target, r.line, r.path.join("::")));
            }
        }
        let python = tokenize(src)
            .into_iter()
            .find(|(t, _)| matches!(t, Tok::Ident(s) if s == "pyo3" || s == "numpy"));
        if let (Some((_, line)), false) = (python, group_of(file) == PYTHON_GROUP) {
            errors.push(format!(
                "{file}:{line}: Python bindings outside {PYTHON_GROUP}/"
            ));
        }
    }
    (g, errors)
}

/// Every breach of the layer rule in `sources` (paths relative to `rust/`, `/`-separated).
fn violations(sources: &[(String, String)]) -> Vec<String> {
    let (g, mut errors) = graph(sources);
    for (file, edges) in &g {
        if ROOT_FILES.contains(&file.as_str()) {
            continue;
        }
        let group = group_of(file);
        let Some(layer) = layer_of(group) else {
            errors.push(format!(
                "{file}: group `{group}` has no layer (add it to LAYERS)"
            ));
            continue;
        };
        for (target, line, path) in edges {
            let tg = group_of(target);
            if ROOT_FILES.contains(&target.as_str()) {
                errors.push(format!(
                    "{file}:{line}: `{path}` names the crate root; name the defining module"
                ));
            } else if tg != group && !matches!(layer_of(tg), Some(l) if l < layer) {
                let on = layer_of(tg).map_or("no layer".into(), |l| format!("layer {l}"));
                errors.push(format!(
                    "{file}:{line}: `{path}` ({target}, group `{tg}` on {on}) is not below \
                     `{group}` (layer {layer})"
                ));
            }
        }
    }
    errors.extend(find_cycle(&g));
    errors
}

/// A cycle of the file graph, as an error message, if there is one (depth-first search).
fn find_cycle(g: &Graph) -> Option<String> {
    fn visit(
        f: &str,
        g: &Graph,
        done: &mut BTreeSet<String>,
        stack: &mut Vec<String>,
    ) -> Option<String> {
        if let Some(k) = stack.iter().position(|s| s == f) {
            let mut cycle = stack[k..].to_vec();
            cycle.push(f.to_owned());
            return Some(format!("file cycle: {}", cycle.join(" -> ")));
        }
        if done.contains(f) {
            return None;
        }
        stack.push(f.to_owned());
        for (target, _, _) in g.get(f).into_iter().flatten() {
            if let Some(c) = visit(target, g, done, stack) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(f.to_owned());
        None
    }
    let mut done = BTreeSet::new();
    g.keys()
        .find_map(|f| visit(f, g, &mut done, &mut Vec::new()))
}

/// Every `.rs` file under `dir`, as (path relative to `root`, contents).
fn read_sources(root: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("source folder is readable")
        .map(|e| e.expect("directory entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            read_sources(root, &p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(root).expect("under root");
            let rel = rel.to_string_lossy().replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&p).expect("source is UTF-8")));
        }
    }
}

fn crate_sources() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("rust");
    let mut out = Vec::new();
    read_sources(&root, &root, &mut out);
    out
}

fn files(list: &[(&str, &str)]) -> Vec<(String, String)> {
    list.iter()
        .map(|(f, s)| (f.to_string(), s.to_string()))
        .collect()
}

#[test]
fn the_crate_obeys_its_layers() {
    let sources = crate_sources();
    let errors = violations(&sources);
    assert!(
        errors.is_empty(),
        "layer rule broken:\n{}",
        errors.join("\n")
    );
    // Guard against a parser that silently finds nothing.
    let (g, _) = graph(&sources);
    for (from, to) in [
        ("model/plant.rs", "control/lti.rs"),
        ("expr/tape.rs", "num/mod.rs"),
        (
            "integrate/multirate/mod.rs",
            "integrate/multirate/fast_block.rs",
        ),
        ("run/stepping.rs", "run/score.rs"),
    ] {
        assert!(
            g[from].iter().any(|(t, _, _)| t == to),
            "{from} -> {to} not seen"
        );
    }
}

#[test]
fn an_upward_reference_is_reported() {
    let src = files(&[
        ("lib.rs", "pub mod expr; pub mod model;"),
        ("model/mod.rs", "pub mod plant;"),
        ("model/plant.rs", "pub struct Plant;"),
        (
            "expr/mod.rs",
            "fn f() -> crate::model::plant::Plant { todo!() }",
        ),
    ]);
    let errors = violations(&src);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].starts_with("expr/mod.rs:1: `crate::model::plant::Plant`"));
}

#[test]
fn a_cycle_inside_a_group_is_reported() {
    let src = files(&[
        ("model/mod.rs", "mod a; mod b;"),
        ("model/a.rs", "use super::b::B;\npub struct A;"),
        ("model/b.rs", "mod inner { use super::super::a::A; }"),
    ]);
    let errors = violations(&src);
    assert_eq!(
        errors,
        ["file cycle: model/a.rs -> model/b.rs -> model/a.rs"]
    );
}

#[test]
fn use_trees_resolve_to_the_deepest_module() {
    let src = files(&[
        ("lib.rs", ""),
        ("num/mod.rs", ""),
        ("model/mod.rs", "pub use spec::X;"),
        ("model/spec.rs", ""),
        ("model/plant.rs", ""),
        (
            "run/a.rs",
            "use crate::{model::{plant::{self, P as Q}, spec::*}, num::dot};\n\
             // use crate::py::x;\n\
             /* crate::py::y */ const S: &str = \"crate::py::z\"; const C: char = '\"';\n\
             pub(in crate::py) fn f<'a>(x: &'a u8) {}",
        ),
    ]);
    let (g, errors) = graph(&src);
    assert!(errors.is_empty(), "{errors:?}");
    let targets: BTreeSet<&str> = g["run/a.rs"].iter().map(|(t, _, _)| t.as_str()).collect();
    assert_eq!(
        targets,
        BTreeSet::from(["model/plant.rs", "model/spec.rs", "num/mod.rs"])
    );
    assert_eq!(g["model/mod.rs"][0].0, "model/spec.rs");
}

#[test]
fn root_references_unknown_groups_and_path_attributes_are_reported() {
    let src = files(&[
        ("lib.rs", "pub use model::X;"),
        (
            "model/mod.rs",
            "use crate::Result;\n#[path = \"t.rs\"]\nmod tests;",
        ),
        ("extra/mod.rs", "use pyo3::prelude::*;"),
    ]);
    let errors = violations(&src).join("\n");
    assert!(errors.contains("model/mod.rs:1: `crate::Result` names the crate root"));
    assert!(errors.contains("model/mod.rs:2: #[path]"));
    assert!(errors.contains("extra/mod.rs: group `extra` has no layer"));
    assert!(errors.contains("extra/mod.rs:1: Python bindings outside py/"));
}
