//! The QGIS plugin's metadata.txt: the plugin's own keys (its name, what it
//! does, its QGIS version) from `qgis/runout_processing/metadata.txt`, and
//! those the official plugin repository checks for a working project (the
//! version, the author and email, homepage, repository, tracker) from
//! Cargo.toml's `[package]`, so that each fact has one owner.

/// Cargo.toml's `[package]` fields the metadata takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Package {
    pub version: String,
    /// `authors`, as Cargo gives them: "Name <email>", colon-separated.
    pub authors: String,
    pub homepage: String,
    pub repository: String,
    pub license: String,
}

impl Package {
    /// This build's fields.
    pub fn of_this_build() -> Package {
        Package {
            version: env!("CARGO_PKG_VERSION").into(),
            authors: env!("CARGO_PKG_AUTHORS").into(),
            homepage: env!("CARGO_PKG_HOMEPAGE").into(),
            repository: env!("CARGO_PKG_REPOSITORY").into(),
            license: env!("CARGO_PKG_LICENSE").into(),
        }
    }

    /// The first author's name and email ("runout developers", None).
    fn author(&self) -> (String, Option<String>) {
        let first = self.authors.split(':').next().unwrap_or("").trim();
        match (first.find('<'), first.rfind('>')) {
            (Some(a), Some(b)) if a < b => (first[..a].trim().to_string(), Some(first[a + 1..b].trim().to_string())),
            _ => (first.to_string(), None),
        }
    }

    /// What keeps these fields from the official repository's form, each
    /// in words naming its Cargo.toml key; empty where nothing does.
    ///
    /// ```
    /// use runout::app::plugin_metadata::Package;
    /// let p = Package {
    ///     version: "0.1.0".into(),
    ///     authors: "Ada Avalanche <ada@snow.example.org>".into(),
    ///     homepage: "".into(),
    ///     repository: "https://codeberg.org/runout/runout".into(),
    ///     license: "MIT OR Apache-2.0".into(),
    /// };
    /// assert_eq!(p.placeholders(), [
    ///     "package.authors' email ada@snow.example.org is a placeholder",
    ///     "package.homepage is not set",
    /// ]);
    /// ```
    pub fn placeholders(&self) -> Vec<String> {
        let placeholder = |v: &str| {
            let v = v.to_ascii_lowercase();
            ["example.", "localhost", "127.0.0.1", "todo", "xxx"].iter().any(|w| v.contains(w))
        };
        let mut out = Vec::new();
        match self.author() {
            (name, _) if name.is_empty() => out.push("package.authors is not set".to_string()),
            (_, None) => out.push("package.authors gives no email (\"Name <email>\")".to_string()),
            (_, Some(e)) if !e.contains('@') || placeholder(&e) => {
                out.push(format!("package.authors' email {e} is a placeholder"))
            }
            _ => {}
        }
        for (key, url) in [("homepage", &self.homepage), ("repository", &self.repository)] {
            if url.trim().is_empty() {
                out.push(format!("package.{key} is not set"));
            } else if !url.starts_with("https://") || placeholder(url) {
                out.push(format!(
                    "package.{key} {url} is a placeholder (the repository needs a working https address)"
                ));
            }
        }
        if self.license.trim().is_empty() {
            out.push("package.license is not set".to_string());
        }
        out
    }

    /// metadata.txt: `template`'s lines with the keys these fields own
    /// written from them (and `icon`, `experimental` for a 0.x version); a
    /// field not set is left out.
    ///
    /// ```
    /// use runout::app::plugin_metadata::Package;
    /// let p = Package { version: "0.2.0".into(), authors: "A <a@b.org>".into(), homepage: "https://h.org".into(), repository: "https://r.org/runout".into(), license: "MIT".into() };
    /// let m = p.metadata("[general]\nname=runout\nversion=9\n");
    /// assert!(m.starts_with("[general]\nname=runout\nversion=0.2.0\n"));
    /// assert!(m.contains("\nauthor=A\nemail=a@b.org\n") && m.contains("\ntracker=https://r.org/runout/issues\n"));
    /// assert!(m.contains("\nexperimental=True\n") && m.contains("\nicon=icon.svg\n"));
    /// ```
    pub fn metadata(&self, template: &str) -> String {
        let (author, email) = self.author();
        let repository = self.repository.trim_end_matches('/');
        let experimental = if self.version.starts_with("0.") { "True" } else { "False" };
        let owned: Vec<(&str, String)> = vec![
            ("version", self.version.clone()),
            ("author", author),
            ("email", email.unwrap_or_default()),
            ("homepage", self.homepage.clone()),
            ("repository", repository.to_string()),
            // The tracker of a repository host's usual layout.
            ("tracker", if repository.is_empty() { String::new() } else { format!("{repository}/issues") }),
            ("icon", "icon.svg".into()),
            ("experimental", experimental.into()),
        ];
        let mut lines: Vec<String> = template
            .lines()
            .filter(|l| !owned.iter().any(|(k, _)| l.split('=').next().is_some_and(|key| key.trim() == *k)))
            .map(String::from)
            .collect();
        // After [general]'s name, in the order QGIS's documentation gives.
        let at = lines.iter().position(|l| l.starts_with("name=")).map_or(lines.len(), |i| i + 1);
        // A field not set is left out, not written empty.
        for (k, (key, value)) in owned.iter().filter(|(_, v)| !v.is_empty()).enumerate() {
            lines.insert(at + k, format!("{key}={value}"));
        }
        lines.join("\n") + "\n"
    }
}
