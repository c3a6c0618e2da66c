//! The report's HTML: the Markdown subset `report.md` uses (headings, paragraphs, tables, images,
//! inline code and bold) as one self-contained page with the SVGs inline.
use std::fmt::Write as _;

/// The report's Markdown subset (headings, paragraphs, tables, images) as one self-contained HTML
/// page with the SVGs inline.
pub fn markdown_to_html(md: &str, files: &[(String, String)]) -> String {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let inline = |s: &str| {
        let mut r = String::new();
        let mut code = false;
        let mut bold = false;
        let chars: Vec<char> = esc(s).chars().collect();
        let mut i = 0;
        while i < chars.len() {
            if chars[i] == '`' {
                r.push_str(if code { "</code>" } else { "<code>" });
                code = !code;
            } else if chars[i] == '*' && i + 1 < chars.len() && chars[i + 1] == '*' {
                r.push_str(if bold { "</b>" } else { "<b>" });
                bold = !bold;
                i += 1;
            } else {
                r.push(chars[i]);
            }
            i += 1;
        }
        r
    };
    let mut html = String::from("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>ride paper report</title><style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;line-height:1.45}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px}code{background:#f4f4f4}svg{max-width:100%;height:auto}</style></head><body>\n");
    let mut in_table = false;
    let mut header_done = false;
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            let cells: Vec<&str> = t.trim_matches('|').split('|').map(str::trim).collect();
            if cells
                .iter()
                .all(|c| c.chars().all(|ch| ch == '-' || ch == ':') && !c.is_empty())
            {
                continue;
            }
            if !in_table {
                html.push_str("<table>\n");
                in_table = true;
                header_done = false;
            }
            let tag = if header_done { "td" } else { "th" };
            html.push_str("<tr>");
            for c in cells {
                let _ = write!(html, "<{tag}>{}</{tag}>", inline(c));
            }
            html.push_str("</tr>\n");
            header_done = true;
            continue;
        }
        if in_table {
            html.push_str("</table>\n");
            in_table = false;
        }
        if let Some(rest) = t.strip_prefix("### ") {
            let _ = writeln!(html, "<h3>{}</h3>", inline(rest));
        } else if let Some(rest) = t.strip_prefix("## ") {
            let _ = writeln!(html, "<h2>{}</h2>", inline(rest));
        } else if let Some(rest) = t.strip_prefix("# ") {
            let _ = writeln!(html, "<h1>{}</h1>", inline(rest));
        } else if t.starts_with("![") {
            let path = t.rsplit('(').next().unwrap_or("").trim_end_matches(')');
            match files.iter().find(|(n, _)| n == path) {
                Some((_, svg)) => {
                    let _ = writeln!(html, "<figure>{svg}</figure>");
                }
                None => {
                    let _ = writeln!(html, "<p>[missing figure {}]</p>", esc(path));
                }
            }
        } else if !t.is_empty() {
            let _ = writeln!(html, "<p>{}</p>", inline(t));
        }
    }
    if in_table {
        html.push_str("</table>\n");
    }
    html.push_str("</body></html>\n");
    html
}
