//! Progress on stderr: an indicatif bar when stderr is a terminal, plain stage lines (and
//! nothing per item) when it is a log.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// Progress through `total` steps of one job.
pub struct Progress {
    bar: Option<ProgressBar>,
    total: u64,
    done: std::sync::atomic::AtomicU64,
}

impl Progress {
    /// Progress through `total` steps of what `label` names (`"root angles"`).
    pub fn new(total: u64, label: &str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total);
            let template = format!("{{bar:30}} {{pos}}/{{len}} {label} {{msg}} [{{elapsed}}]");
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style);
            }
            bar
        });
        Self {
            bar,
            total,
            done: Default::default(),
        }
    }

    /// One step done, named: on the bar as its message, in a log as `[i/total] what`.
    pub fn stage(&self, what: &str) {
        let i = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        match &self.bar {
            Some(bar) => {
                bar.set_message(what.to_string());
                bar.inc(1);
            }
            None => eprintln!("[{i}/{}] {what}", self.total),
        }
    }

    /// One step done, unnamed (a sweep's item): only the bar moves.
    pub fn tick(&self) {
        self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    /// A line on stderr that does not tear the bar.
    pub fn println(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
