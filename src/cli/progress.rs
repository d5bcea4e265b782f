//! A stage spinner for long library calls: drawn on a terminal, silent with `--quiet` or when
//! stderr is piped (see [`Global::show_progress`]).

use super::Global;
use indicatif::{ProgressBar, ProgressStyle};
use std::time::Duration;

/// Shows what is being done and for how long; cleared when dropped.
pub struct Spinner(Option<ProgressBar>);

impl Spinner {
    /// A spinner showing `message`, or nothing when progress is off.
    pub fn start(global: &Global, message: impl Into<String>) -> Spinner {
        if !global.show_progress() {
            return Spinner(None);
        }
        let bar = ProgressBar::new_spinner();
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        bar.set_message(message.into());
        bar.enable_steady_tick(Duration::from_millis(120));
        Spinner(Some(bar))
    }

    /// Moves on to the next stage.
    pub fn stage(&self, message: impl Into<String>) {
        if let Some(bar) = &self.0 {
            bar.set_message(message.into());
        }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}
