//! The library's layers only point down, and no file imports another that
//! imports it back: read from the source itself.
//!
//! Each file of `src/` is a module; an edge runs from it to every module
//! it names (`crate::a::b`, `super::c`, a child module of a `mod.rs`, and
//! `runout::a` in `main.rs`). The layers, bottom up: `science` (the model,
//! pure), `outcome` (a path's typed result), `io` (input and output, which
//! do not use each other), `app` (the commands), and `main.rs`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module of the crate, by its path (`io::output::table`), and what it names.
struct Module {
    file: PathBuf,
    names: BTreeSet<String>,
}

fn source_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            source_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// `src/io/output/table.rs` is `io::output::table`; `mod.rs` is its folder's
/// module; `lib.rs` the crate root (""), `main.rs` the binary ("main").
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    match parts.as_slice() {
        [only] if only == "lib" => String::new(),
        [.., last] if last == "mod" => parts[..parts.len() - 1].join("::"),
        _ => parts.join("::"),
    }
}

/// The code of a file without its unit tests (a `#[cfg(test)]` module at
/// the end) and without comments: what the library itself uses.
fn code(text: &str) -> String {
    let text = match text.find("#[cfg(test)]\nmod ") {
        Some(i) => &text[..i],
        None => text,
    };
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Paths like `a::b::c` that follow `prefix::` in `text`, with the groups
/// of a `use` spread out: `crate::a::{b, c::d}` names `a::b` and `a::c::d`.
fn paths_after(text: &str, prefix: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(prefix) {
        let before = rest[..i].chars().last();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        spread("", rest, &mut found);
    }
    found
}

/// The paths at the start of `text` (after `base::`), into `found`.
fn spread(base: &str, text: &str, found: &mut Vec<String>) {
    let path: String = text.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
    let after = &text[path.len()..];
    let full = join(base, path.trim_end_matches(':'));
    if path.ends_with("::") && after.starts_with('{') {
        // The group's items, split at the commas outside inner groups.
        let mut depth = 0;
        let mut start = 1;
        for (k, c) in after.char_indices() {
            match c {
                '{' => depth += 1,
                '}' | ',' if depth == 1 => {
                    spread(&full, after[start..k].trim_start(), found);
                    start = k + 1;
                    if c == '}' {
                        break;
                    }
                }
                '}' => depth -= 1,
                _ => {}
            }
        }
    } else {
        found.push(full);
    }
}

fn parent(module: &str) -> String {
    module.rsplit_once("::").map_or(String::new(), |(p, _)| p.to_string())
}

fn join(base: &str, rest: &str) -> String {
    match (base.is_empty(), rest.is_empty()) {
        (true, _) => rest.to_string(),
        (_, true) => base.to_string(),
        _ => format!("{base}::{rest}"),
    }
}

/// The longest known module that `path` lies in.
fn resolve(path: &str, known: &BTreeMap<String, Module>) -> Option<String> {
    let mut p = path.to_string();
    loop {
        if !p.is_empty() && known.contains_key(&p) {
            return Some(p);
        }
        if p.is_empty() {
            return None;
        }
        p = parent(&p);
    }
}

fn modules() -> BTreeMap<String, Module> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    source_files(&src, &mut files);
    let mut known: BTreeMap<String, Module> = BTreeMap::new();
    for f in &files {
        known.insert(module_of(&src, f), Module { file: f.clone(), names: BTreeSet::new() });
    }
    let keys: Vec<String> = known.keys().cloned().collect();
    for m in keys {
        let file = known[&m].file.clone();
        let text = code(&std::fs::read_to_string(&file).unwrap());
        let is_mod_rs = file.file_name().is_some_and(|n| n == "mod.rs");
        let mut named = Vec::new();
        let root = if m == "main" { "runout::" } else { "crate::" };
        named.extend(paths_after(&text, root));
        // `super` is the parent of the module, whether the file is a
        // folder's mod.rs or a file in the folder.
        named.extend(paths_after(&text, "super::").into_iter().map(|p| join(&parent(&m), &p)));
        if is_mod_rs {
            // A mod.rs names its children without a prefix.
            for line in text.lines() {
                if let Some(child) =
                    line.trim().trim_start_matches("pub ").strip_prefix("mod ").and_then(|c| c.strip_suffix(';'))
                {
                    if text.contains(&format!("{child}::")) {
                        named.push(join(&m, child));
                    }
                }
            }
        }
        let names: BTreeSet<String> =
            named.iter().filter_map(|p| resolve(p, &known)).filter(|target| *target != m).collect();
        known.get_mut(&m).unwrap().names = names;
    }
    known
}

/// Bottom-up rank of a module's layer.
fn layer(module: &str) -> (usize, &'static str) {
    match module.split("::").next().unwrap_or("") {
        "science" => (0, "science"),
        "outcome" => (1, "outcome"),
        "io" => (2, "io"),
        "app" => (3, "app"),
        "main" => (4, "main"),
        _ => (5, "the crate root"),
    }
}

#[test]
fn layers_only_point_down() {
    let known = modules();
    let mut wrong = Vec::new();
    for (m, module) in &known {
        if m.is_empty() {
            continue;
        }
        for target in &module.names {
            let (from, to) = (layer(m), layer(target));
            let sideways = (m.starts_with("io::input") && target.starts_with("io::output"))
                || (m.starts_with("io::output") && target.starts_with("io::input"));
            if to.0 > from.0 || sideways {
                wrong.push(format!("{m} ({}) uses {target} ({})", from.1, to.1));
            }
        }
    }
    assert!(wrong.is_empty(), "imports that point up or sideways:\n{}", wrong.join("\n"));
    // The science has no GDAL in it.
    for (m, module) in known.iter().filter(|(m, _)| layer(m).0 <= 1) {
        let text = code(&std::fs::read_to_string(&module.file).unwrap());
        assert!(
            !text.contains("gdal::") && !text.contains("gdal_sys"),
            "{m} uses GDAL: the science and its results are pure"
        );
    }
}

#[test]
fn no_file_imports_one_that_imports_it_back() {
    let known = modules();
    // Tarjan's strongly connected components over the files.
    struct State<'a> {
        known: &'a BTreeMap<String, Module>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        circles: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        let i = s.index.len();
        s.index.insert(v, i);
        s.low.insert(v, i);
        s.stack.push(v);
        s.on_stack.insert(v);
        for w in &s.known[v].names {
            let w = w.as_str();
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.circles.push(component);
            }
        }
    }
    let mut s = State {
        known: &known,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        circles: Vec::new(),
    };
    for m in known.keys() {
        if !s.index.contains_key(m.as_str()) {
            visit(&mut s, m);
        }
    }
    let shown: Vec<String> = s.circles.iter().map(|c| c.join(" <-> ")).collect();
    assert!(shown.is_empty(), "files that import each other, directly or round a circle:\n{}", shown.join("\n"));
}

#[test]
fn the_reader_of_the_source_finds_what_it_should() {
    // The checks above are only as good as this reading: known edges of
    // the crate must be seen.
    let known = modules();
    assert!(known["science::beta"].names.contains("science::profile"), "{:?}", known["science::beta"].names);
    assert!(known["main"].names.iter().any(|n| n.starts_with("app")), "{:?}", known["main"].names);
    assert!(layer("science::zones").0 < layer("io::output::layers").0);
}

/// The modules of the application layer (`app::...`), their code without
/// unit tests and comments.
fn application_code() -> Vec<(String, String)> {
    modules()
        .into_iter()
        .filter(|(m, _)| m.starts_with("app"))
        .map(|(m, module)| (m, code(&std::fs::read_to_string(&module.file).unwrap())))
        .collect()
}

#[test]
fn the_application_writes_no_file_and_calls_neither_gdal_nor_another_program() {
    // File formats, GDAL and external programs are io's: app/ decides what
    // is written, io writes it.
    let forbidden = [
        "gdal::",
        "gdal_sys",
        "fs::write",
        "File::create",
        "fs::create_dir",
        "fs::rename",
        "fs::remove_file",
        "fs::remove_dir",
        "OpenOptions",
        "process::Command",
        "postcard::",
        "zip::",
    ];
    // `zip::` but not `plugin_zip::`: a name that starts there.
    let mentions = |text: &str, name: &str| {
        text.match_indices(name).any(|(i, _)| !text[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_'))
    };
    let mut wrong = Vec::new();
    for (m, text) in application_code() {
        for f in forbidden.iter().filter(|f| mentions(&text, f)) {
            wrong.push(format!("{m} uses {f}"));
        }
    }
    assert!(wrong.is_empty(), "the application layer does io's work:\n{}", wrong.join("\n"));
    // The check sees what it looks for: io does write files and call GDAL.
    let io = modules();
    let text = code(&std::fs::read_to_string(&io["io::fit_file"].file).unwrap());
    assert!(text.contains("fs::write"), "the reading of the source misses io's writes");
}

#[test]
fn layers_are_joined_by_type_not_by_name() {
    // Nothing turns a layer's name back into a layer, or tells layers
    // apart by the words of their names: styles, classes, opacity and the
    // project's layer list take `Layer`.
    let mut wrong = Vec::new();
    for (m, module) in modules() {
        let text = code(&std::fs::read_to_string(&module.file).unwrap());
        for f in ["Layer::named(", ".ends_with(\"polygons\")", "layers: &'a [&'a str]"] {
            if text.contains(f) {
                wrong.push(format!("{m}: {f}"));
            }
        }
    }
    assert!(wrong.is_empty(), "layers looked up by name:\n{}", wrong.join("\n"));
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/io/output");
    let style = std::fs::read_to_string(src.join("style.rs")).unwrap();
    for signature in
        ["pub fn style(layer: Layer", "pub fn qml(layer: Layer", "pub fn layer_styles(styles: &[(Layer, String)])"]
    {
        assert!(style.contains(signature), "style.rs: {signature}");
    }
    let layers = std::fs::read_to_string(src.join("layers.rs")).unwrap();
    assert!(layers.contains("pub fn class_labels(layer: Layer"), "layers.rs: class_labels takes a Layer");
}
