//! Progress of running programs, fed from their logs: an indicatif bar per solver when stderr
//! is a terminal, plain periodic lines otherwise (CI logs).

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Written by the log follower thread, read by the progress ticker: no lock on the hot path.
#[derive(Debug)]
pub struct Live {
    time_bits: AtomicU64,
    steps: AtomicU64,
    monitor_bits: AtomicU64,
}

impl Default for Live {
    fn default() -> Self {
        Self {
            time_bits: AtomicU64::new(f64::NAN.to_bits()),
            steps: AtomicU64::new(0),
            monitor_bits: AtomicU64::new(f64::NAN.to_bits()),
        }
    }
}

impl Live {
    /// Record the start of a step at simulated time `t`.
    pub fn step(&self, t: f64) {
        self.time_bits.store(t.to_bits(), Ordering::Relaxed);
        self.steps.fetch_add(1, Ordering::Relaxed);
    }

    /// Latest simulated time seen, if any.
    pub fn time(&self) -> Option<f64> {
        Some(f64::from_bits(self.time_bits.load(Ordering::Relaxed))).filter(|t| !t.is_nan())
    }

    /// Record the latest value of the monitored quantity (e.g. a maximum Courant number).
    pub fn monitor(&self, value: f64) {
        self.monitor_bits.store(value.to_bits(), Ordering::Relaxed);
    }

    /// Latest monitored value seen, if any.
    pub fn last_monitor(&self) -> Option<f64> {
        Some(f64::from_bits(self.monitor_bits.load(Ordering::Relaxed))).filter(|c| !c.is_nan())
    }

    /// Number of steps seen.
    pub fn steps(&self) -> u64 {
        self.steps.load(Ordering::Relaxed)
    }
}

/// Remaining wall time: (end - t) / ((t - t0) / elapsed), the simulated-time rate since t0.
pub fn eta_seconds(t0: f64, t: f64, elapsed: f64, end: f64) -> Option<f64> {
    let rate = (t - t0) / elapsed;
    (rate > 0.0 && elapsed > 0.0 && rate.is_finite()).then(|| ((end - t) / rate).max(0.0))
}

// Fraction of [start, end] reached at t, clamped to [0, 1].
fn fraction(t: f64, start: f64, end: f64) -> f64 {
    ((t - start) / (end - start)).clamp(0.0, 1.0)
}

/// `1:02:03`, `2:03` or `45s`.
pub fn format_duration(secs: f64) -> String {
    let s = secs.round().max(0.0) as u64;
    match (s / 3600, (s / 60) % 60, s % 60) {
        (0, 0, s) => format!("{s}s"),
        (0, m, s) => format!("{m}:{s:02}"),
        (h, m, s) => format!("{h}:{m:02}:{s:02}"),
    }
}

/// One progress summary: `t = 0.12 / 0.8 (15.0 %), 41.2 steps/s, ETA 17s`; the percentage
/// is of the stage's own span of simulated time, from `start` to `end`.
pub fn summary(
    t: Option<f64>,
    start: f64,
    end: Option<f64>,
    steps_per_s: Option<f64>,
    eta: Option<f64>,
) -> String {
    let mut s = match (t, end) {
        (Some(t), Some(e)) if e > start => {
            format!("t = {t} / {e} ({:.1} %)", 100.0 * fraction(t, start, e))
        }
        (Some(t), _) => format!("t = {t}"),
        (None, _) => "starting".to_string(),
    };
    if let Some(r) = steps_per_s {
        s.push_str(&format!(", {r:.1} steps/s"));
    }
    if let Some(eta) = eta {
        s.push_str(&format!(", ETA {}", format_duration(eta)));
    }
    s
}

/// How progress is shown.
#[derive(Debug, Clone)]
pub enum ProgressHub {
    /// One bar per running program (stderr is a terminal).
    Bars(MultiProgress),
    /// A plain line per program every `every` (stderr is not a terminal).
    Plain { every: Duration },
    /// Nothing (tests, benchmarks).
    Off,
}

impl ProgressHub {
    /// Bars when stderr is a terminal, plain lines every 10 s otherwise.
    pub fn auto() -> Self {
        if std::io::stderr().is_terminal() {
            ProgressHub::Bars(MultiProgress::with_draw_target(ProgressDrawTarget::stderr()))
        } else {
            ProgressHub::Plain {
                every: Duration::from_secs(10),
            }
        }
    }

    /// Print a line without tearing the bars (through indicatif when bars are shown).
    pub fn println(&self, line: &str) {
        match self {
            ProgressHub::Bars(mp) => {
                if mp.println(line).is_err() {
                    eprintln!("{line}");
                }
            }
            _ => eprintln!("{line}"),
        }
    }

    /// How often the supervisor should sample the live state.
    pub fn tick(&self) -> Duration {
        match self {
            ProgressHub::Bars(_) => Duration::from_millis(250),
            ProgressHub::Plain { every } => *every,
            ProgressHub::Off => Duration::from_secs(3600),
        }
    }

    /// Start tracking one program that runs from simulated time `start` to `end`.
    pub fn track(&self, label: &str, start: f64, end: Option<f64>) -> Tracker {
        let bar = match self {
            ProgressHub::Bars(mp) => {
                let bar = mp.add(ProgressBar::new(1000));
                // A bar when the end time is known, a spinner otherwise; short enough for 80
                // columns.
                let template = if end.is_some() {
                    "{prefix} [{bar:20}] {msg}"
                } else {
                    "{prefix} {spinner} {msg}"
                };
                let style = ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> ");
                bar.set_style(style);
                bar.set_prefix(label.to_string());
                Some(bar)
            }
            _ => None,
        };
        Tracker {
            label: label.to_string(),
            start,
            end,
            bar,
            plain: matches!(self, ProgressHub::Plain { .. }),
            first: None,
        }
    }
}

/// Progress of one program.
#[derive(Debug)]
pub struct Tracker {
    label: String,
    start: f64,
    end: Option<f64>,
    bar: Option<ProgressBar>,
    plain: bool,
    first: Option<(Instant, f64, u64)>,
}

impl Tracker {
    /// The current summary line for the live state.
    pub fn sample(&mut self, live: &Live) -> String {
        let t = live.time();
        let steps = live.steps();
        let now = Instant::now();
        if self.first.is_none()
            && let Some(t) = t
        {
            self.first = Some((now, t, steps));
        }
        let (rate, eta) = match (self.first, t) {
            (Some((t_first, sim0, steps0)), Some(t)) => {
                let el = now.duration_since(t_first).as_secs_f64();
                let rate = (el > 0.5).then(|| (steps - steps0) as f64 / el);
                let eta = self.end.and_then(|e| eta_seconds(sim0, t, el, e));
                (rate, eta)
            }
            _ => (None, None),
        };
        if let (Some(bar), Some(t), Some(e)) = (&self.bar, t, self.end)
            && e > self.start
        {
            bar.set_position((1000.0 * fraction(t, self.start, e)) as u64);
        }
        summary(t, self.start, self.end, rate, eta)
    }

    /// Show the current state (bar message, or a plain line on stderr).
    pub fn show(&mut self, live: &Live) {
        let line = self.sample(live);
        if let Some(bar) = &self.bar {
            bar.set_message(line);
        } else if self.plain {
            eprintln!("[{}] {line}", self.label);
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eta_from_simulated_time_rate() {
        // 0.1 s simulated in 10 s wall -> 0.01 per s; 0.7 left -> 70 s.
        let eta = eta_seconds(0.0, 0.1, 10.0, 0.8).unwrap();
        assert!((eta - 70.0).abs() < 1e-9);
        assert_eq!(eta_seconds(0.1, 0.1, 10.0, 0.8), None);
        assert_eq!(format_duration(70.0), "1:10");
        assert_eq!(format_duration(3725.0), "1:02:05");
        assert_eq!(format_duration(5.0), "5s");
    }

    #[test]
    fn summary_line() {
        assert_eq!(
            summary(Some(0.2), 0.0, Some(0.8), Some(40.0), Some(15.0)),
            "t = 0.2 / 0.8 (25.0 %), 40.0 steps/s, ETA 15s"
        );
        assert_eq!(summary(None, 0.0, Some(0.8), None, None), "starting");
        // A stage that starts later (settling from 0.8 to 3.0) counts from its own start.
        assert_eq!(
            summary(Some(1.35), 0.8, Some(3.0), None, None),
            "t = 1.35 / 3 (25.0 %)"
        );
    }

    #[test]
    fn tracker_reports_fraction_of_end_time() {
        let live = Live::default();
        let mut t = ProgressHub::Off.track("morph/pimpleFoam", 0.0, Some(0.8));
        assert_eq!(t.sample(&live), "starting");
        live.step(0.2);
        assert_eq!(t.sample(&live), "t = 0.2 / 0.8 (25.0 %)");
    }

    #[test]
    fn live_state_round_trips() {
        let l = Live::default();
        assert_eq!(l.time(), None);
        l.step(0.001);
        l.step(0.002);
        assert_eq!(l.time(), Some(0.002));
        assert_eq!(l.steps(), 2);
    }
}
