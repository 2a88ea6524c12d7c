//! Self-contained HTML pages (`report.html` of a run, a suite and a sweep): every text escaped,
//! CSS inline, images embedded as data URIs, no script and no external address, so a page is
//! one file that opens anywhere and its bytes depend only on what it shows.

use base64::Engine;
use serde::Serialize;

/// The page's style sheet.
const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;margin:24px auto;max-width:1180px;padding:0 16px;color:#1a1a1a;background:#fff}\
h1{font-size:24px;margin:0 0 4px}h2{font-size:18px;margin:28px 0 8px;border-bottom:1px solid #ccc;padding-bottom:4px}\
p.sub{color:#555;margin:0 0 12px}\
table{border-collapse:collapse;margin:4px 0 12px;font-size:14px}\
th,td{border:1px solid #d0d0d0;padding:4px 10px;text-align:left;vertical-align:top}\
th{background:#f2f2f2}td.num{text-align:right;font-variant-numeric:tabular-nums}\
.pass{color:#126b12;font-weight:bold}.fail{color:#b00000;font-weight:bold}\
.verdict{display:inline-block;padding:2px 10px;border-radius:4px;color:#fff}\
.verdict.pass{background:#2e8b2e}.verdict.fail{background:#c62828}\
figure{margin:8px 0 20px}figure img{max-width:100%;border:1px solid #ddd}\
figcaption{font-size:13px;color:#444;margin-top:4px}";

/// `text` with `&`, `<`, `>`, `"` and `'` escaped, safe in element content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A `data:` URI of `bytes` of media type `mime` (`image/png`, `image/svg+xml`).
pub fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!(
        "data:{mime};base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

/// The name serde gives a unit enum value (`completed`, `off_track`), as `summary.json` spells it.
pub fn serde_name<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => String::new(),
    }
}

/// `v` with `digits` decimals, or `-` for none.
pub fn num(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "-".into())
}

/// A page under construction: append sections, then `finish`.
#[derive(Debug, Clone)]
pub struct Page {
    body: String,
    title: String,
}

/// A table cell: text (escaped when the page is written), a number (right-aligned), a
/// verdict (coloured), or markup made by this module (a link).
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Plain text.
    Text(String),
    /// A figure, right-aligned.
    Num(String),
    /// Pass or fail.
    Verdict(bool),
    /// A link to `href` (relative) with text.
    Link {
        /// Where it points, relative to the page.
        href: String,
        /// Its text.
        text: String,
    },
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Cell {
        Cell::Text(s.into())
    }

    /// A number cell.
    pub fn num(s: impl Into<String>) -> Cell {
        Cell::Num(s.into())
    }

    fn html(&self) -> String {
        match self {
            Cell::Text(s) => format!("<td>{}</td>", escape(s)),
            Cell::Num(s) => format!("<td class=\"num\">{}</td>", escape(s)),
            Cell::Verdict(true) => "<td class=\"pass\">pass</td>".into(),
            Cell::Verdict(false) => "<td class=\"fail\">FAIL</td>".into(),
            Cell::Link { href, text } => {
                format!("<td><a href=\"{}\">{}</a></td>", escape(href), escape(text))
            }
        }
    }
}

impl Page {
    /// A page with this title (also its first heading).
    pub fn new(title: &str) -> Page {
        Page {
            body: format!("<h1>{}</h1>\n", escape(title)),
            title: title.to_owned(),
        }
    }

    /// A line under the title, with a PASS or FAIL badge when `verdict` is given.
    pub fn subtitle(&mut self, text: &str, verdict: Option<bool>) {
        let badge = match verdict {
            Some(true) => "<span class=\"verdict pass\">PASS</span> ",
            Some(false) => "<span class=\"verdict fail\">FAIL</span> ",
            None => "",
        };
        self.body
            .push_str(&format!("<p class=\"sub\">{badge}{}</p>\n", escape(text)));
    }

    /// A section heading.
    pub fn heading(&mut self, text: &str) {
        self.body.push_str(&format!("<h2>{}</h2>\n", escape(text)));
    }

    /// A paragraph.
    pub fn paragraph(&mut self, text: &str) {
        self.body.push_str(&format!("<p>{}</p>\n", escape(text)));
    }

    /// A paragraph of links (`href`, text), relative to the page.
    pub fn links(&mut self, label: &str, links: &[(String, String)]) {
        if links.is_empty() {
            return;
        }
        let items: Vec<String> = links
            .iter()
            .map(|(href, text)| format!("<a href=\"{}\">{}</a>", escape(href), escape(text)))
            .collect();
        self.body.push_str(&format!(
            "<p>{}: {}</p>\n",
            escape(label),
            items.join(" · ")
        ));
    }

    /// A table with a header row.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<Cell>]) {
        self.body.push_str("<table>\n<tr>");
        for h in header {
            self.body.push_str(&format!("<th>{}</th>", escape(h)));
        }
        self.body.push_str("</tr>\n");
        for row in rows {
            self.body.push_str("<tr>");
            for c in row {
                self.body.push_str(&c.html());
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
    }

    /// A table of (name, value) rows.
    pub fn facts(&mut self, rows: &[(&str, String)]) {
        let rows: Vec<Vec<Cell>> = rows
            .iter()
            .map(|(k, v)| vec![Cell::text(*k), Cell::num(v.clone())])
            .collect();
        self.table(&["figure", "value"], &rows);
    }

    /// An embedded image (`mime` as for `data_uri`) with a caption; `alt` names it.
    pub fn image(&mut self, alt: &str, caption: &str, mime: &str, bytes: &[u8]) {
        self.body.push_str(&format!(
            "<figure><img alt=\"{}\" src=\"{}\"><figcaption>{}</figcaption></figure>\n",
            escape(alt),
            data_uri(mime, bytes),
            escape(caption)
        ));
    }

    /// The whole page.
    pub fn finish(self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{}</body>\n</html>\n",
            escape(&self.title),
            self.body
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_in_text_is_escaped_everywhere_it_goes() {
        let mut p = Page::new("<b>a & b</b>");
        p.heading("x<y");
        p.table(
            &["h\"1"],
            &[vec![
                Cell::text("<script>"),
                Cell::Link {
                    href: "a\"b/report.html".into(),
                    text: "<i>".into(),
                },
            ]],
        );
        let html = p.finish();
        assert!(html.contains("<title>&lt;b&gt;a &amp; b&lt;/b&gt;</title>"));
        assert!(html.contains("<h2>x&lt;y</h2>"));
        assert!(html.contains("<th>h&quot;1</th>"));
        assert!(html.contains("<td>&lt;script&gt;</td>"));
        assert!(html.contains("href=\"a&quot;b/report.html\""));
        assert!(!html.contains("<script>") && !html.contains("<i>") && !html.contains("<b>"));
    }

    #[test]
    fn a_data_uri_holds_the_bytes_in_base64() {
        assert_eq!(data_uri("image/png", b"Man"), "data:image/png;base64,TWFu");
        assert_eq!(data_uri("image/png", b"Ma"), "data:image/png;base64,TWE=");
    }
}
