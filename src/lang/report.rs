//! A compilation's diagnostics as one report: for people (ariadne, with a count of errors at the
//! end, as rustc prints it) or as JSON for editors.

use super::Output;

impl Output {
    /// Every diagnostic rendered for a terminal (`color`: ANSI colours), then `error: N errors
    /// found` if there are errors.
    pub fn render_report(&self, color: bool) -> String {
        let mut text: String =
            self.diagnostics.iter().map(|d| d.render(&self.sources, color)).collect();
        let errors = self.diagnostics.iter().filter(|d| d.is_error()).count();
        if errors > 0 {
            text.push_str(&format!(
                "error: {errors} error{} found\n",
                if errors == 1 { "" } else { "s" }
            ));
        }
        text
    }

    /// `{"diagnostics": [...]}`, each as [`super::Diagnostic::to_json`] gives it.
    pub fn report_json(&self) -> serde_json::Value {
        let v: Vec<_> = self.diagnostics.iter().map(|d| d.to_json(&self.sources)).collect();
        serde_json::json!({ "diagnostics": v })
    }
}
