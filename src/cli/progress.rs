//! Progress of long library calls: a spinner on a terminal; on a pipe or a file (a run in the
//! background with stderr sent to a log) a plain line at most every [`LOG_INTERVAL`]; nothing
//! with `--quiet`.

use super::Global;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Least time between two progress lines when stderr is not a terminal: a command that ends
/// sooner prints none.
pub const LOG_INTERVAL: Duration = Duration::from_secs(30);

/// Shows what is being done and for how long; cleared when dropped.
pub struct Spinner(Draw);

enum Draw {
    Off,
    Bar(ProgressBar),
    Lines(Mutex<Lines>),
}

/// Plain progress lines, one per interval at most: the latest message and the time elapsed.
struct Lines {
    start: Instant,
    every: Duration,
    /// Elapsed time from which the next line may be written.
    next: Duration,
    out: Box<dyn Write + Send>,
}

impl Lines {
    fn offer(&mut self, message: &str) {
        let elapsed = self.start.elapsed();
        if elapsed >= self.next {
            // A log that cannot be written is no reason to stop the run.
            let _ = writeln!(self.out, "{message} ({:.0} s)", elapsed.as_secs_f64());
            self.next = elapsed + self.every;
        }
    }
}

impl Spinner {
    /// A spinner showing `message` on a terminal, progress lines to stderr otherwise, or
    /// nothing with `--quiet`.
    pub fn start(global: &Global, message: impl Into<String>) -> Spinner {
        if global.quiet {
            return Spinner(Draw::Off);
        }
        if !std::io::stderr().is_terminal() {
            return Spinner::lines(Box::new(std::io::stderr()), LOG_INTERVAL);
        }
        let bar = ProgressBar::new_spinner();
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        bar.set_message(message.into());
        bar.enable_steady_tick(Duration::from_millis(120));
        Spinner(Draw::Bar(bar))
    }

    /// Progress lines into `out`, at most one per `every`, the first after `every`.
    fn lines(out: Box<dyn Write + Send>, every: Duration) -> Spinner {
        Spinner(Draw::Lines(Mutex::new(Lines { start: Instant::now(), every, next: every, out })))
    }

    /// Moves on to the next stage, or reports how far the current one has come.
    pub fn stage(&self, message: impl Into<String>) {
        match &self.0 {
            Draw::Off => {}
            Draw::Bar(bar) => bar.set_message(message.into()),
            Draw::Lines(lines) => {
                if let Ok(mut l) = lines.lock() {
                    l.offer(&message.into());
                }
            }
        }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        if let Draw::Bar(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// A writer whose bytes the test reads back.
    #[derive(Clone, Default)]
    struct Shared(Arc<Mutex<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    fn text(s: &Shared) -> String {
        String::from_utf8(s.0.lock().unwrap().clone()).unwrap()
    }

    #[test]
    fn lines_carry_the_latest_message_and_the_elapsed_time() {
        let out = Shared::default();
        let every = Spinner::lines(Box::new(out.clone()), Duration::ZERO);
        every.stage("solute stage: step 50");
        every.stage(String::from("solute stage: step 100"));
        assert_eq!(text(&out), "solute stage: step 50 (0 s)\nsolute stage: step 100 (0 s)\n");
    }

    #[test]
    fn lines_wait_an_interval_so_short_commands_print_none() {
        let out = Shared::default();
        let hourly = Spinner::lines(Box::new(out.clone()), Duration::from_secs(3600));
        (0..1000).for_each(|k| hourly.stage(format!("step {k}")));
        assert_eq!(text(&out), "");
    }

    #[test]
    fn quiet_draws_nothing() {
        let quiet = Global { quiet: true, threads: None };
        assert!(matches!(Spinner::start(&quiet, "x").0, Draw::Off));
    }
}
