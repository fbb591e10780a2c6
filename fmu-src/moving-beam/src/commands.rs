//! Run-time motion commands: the schedule `planner.schedule` and the input `cmd.position`.
//!
//! Each command starts a new move at its time from the current planned motion to rest at its
//! target (`planner::MoveChain`: the flat output gains `(target - y_old(end)) Phi(t - t1)`),
//! lasting `planner.T` with `planner.timing = fixed`, or with `minimal` the shortest whose
//! planned cart motion, summed with the moves still running, respects `limits.*` (planned when
//! the command arrives: a schedule entry when the step that reaches it starts). A schedule is
//! `"t1:y1; t2:y2; ..."` (time in s : target in m),
//! entries separated by `;`, blanks ignored, an empty string (the default) is none.

use crate::errors::limit_parameter;
use crate::motion::UNBOUNDED_TRAVEL;
use fmu_core::model::Notes;
use fmu_core::ModelError;
use planner::chain::MAX_STEPS;
use planner::plan::MAX_TIME;
use planner::{DriveLimits, MoveChain, MoveEnd, Timing};

/// The schedule parameter's name.
pub const SCHEDULE: &str = "planner.schedule";

/// One command of a schedule: time (s) and target (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    /// Start of the move, s.
    pub time: f64,
    /// Target position of the flat output (the tip, and the cart at rest), m.
    pub target: f64,
}

fn refuse(reason: String) -> ModelError {
    ModelError::parameter(SCHEDULE, reason)
}

/// Longest `planner.schedule` accepted, characters.
pub const MAX_SCHEDULE_CHARS: usize = 1 << 20;
/// Most entries of `planner.schedule`.
pub const MAX_SCHEDULE_ENTRIES: usize = 100_000;
/// Longest entry quoted in a message, characters.
const QUOTED: usize = 80;

/// The entries of `src` in their order (not yet validated against the model): an error names
/// the entry (1-based) and its text (cut to 80 characters). At most [`MAX_SCHEDULE_CHARS`]
/// characters and [`MAX_SCHEDULE_ENTRIES`] entries: the parse is one pass over the text, its
/// memory 16 bytes per entry.
pub fn parse(src: &str) -> Result<Vec<Entry>, ModelError> {
    let chars = src.chars().count();
    if chars > MAX_SCHEDULE_CHARS {
        return Err(refuse(format!(
            "{chars} characters: at most {MAX_SCHEDULE_CHARS} are accepted"
        )));
    }
    let mut entries = Vec::new();
    for (i, raw) in src.split(';').enumerate() {
        let text = raw.trim();
        if text.is_empty() {
            continue;
        }
        let k = i + 1;
        if entries.len() == MAX_SCHEDULE_ENTRIES {
            return Err(refuse(format!("more than {MAX_SCHEDULE_ENTRIES} entries")));
        }
        let full = text;
        let cut: String = full.chars().take(QUOTED).collect();
        let text = if cut.len() < full.len() {
            format!("{cut}...")
        } else {
            cut
        };
        let Some((t, y)) = full.split_once(':') else {
            return Err(refuse(format!(
                "entry {k} ({text:?}) is not \"time:target\" (s : m)"
            )));
        };
        let number = |s: &str, what: &str| {
            s.trim().parse::<f64>().map_err(|_| {
                refuse(format!(
                    "entry {k} ({text:?}): the {what} {:?} is not a number",
                    s.trim()
                ))
            })
        };
        let (time, target) = (number(t, "time")?, number(y, "target")?);
        if !(time.is_finite() && target.is_finite()) {
            return Err(refuse(format!(
                "entry {k} ({text:?}): time and target must be finite"
            )));
        }
        entries.push(Entry { time, target });
    }
    Ok(entries)
}

/// Whether `x` (m) lies in the travel of `limits` (a command target).
pub fn check_target(limits: &DriveLimits, x: f64) -> Result<(), String> {
    limits.check_position(MoveEnd::Target, x).map_err(|e| {
        let bound = |b: f64| {
            if b.abs() >= UNBOUNDED_TRAVEL {
                "unbounded".to_string()
            } else {
                format!("{b} m")
            }
        };
        format!(
            "{e} (limits.positionMin = {}, limits.positionMax = {})",
            bound(limits.position_min),
            bound(limits.position_max)
        )
    })
}

/// Validate a parsed schedule for the experiment starting at `start` (s): ordered (strictly
/// increasing times), not before the start, within `MAX_TIME`, targets inside the travel,
/// commands possible on the plan (a constant `planner.yT`; with fixed timing a converging
/// series), and with fixed timing at most `MAX_STEPS` moves within any `planner.T` (with
/// minimal timing the moves' durations are known only once planned: an entry beyond
/// `MAX_STEPS` running moves is then a warning when it is due).
pub fn validate(
    entries: &[Entry],
    start: f64,
    limits: &DriveLimits,
    timing: Timing,
    chain: &MoveChain,
) -> Result<(), ModelError> {
    if entries.is_empty() {
        return Ok(());
    }
    chain
        .commands_allowed()
        .map_err(|e| refuse(format!("the plan cannot take commands: {e}")))?;
    let big_t = chain.step_duration();
    for (k, e) in entries.iter().enumerate() {
        let n = k + 1;
        if e.time < start {
            return Err(refuse(format!(
                "entry {n} at t = {} s is before the start time {start} s",
                e.time
            )));
        }
        if e.time.abs() > MAX_TIME {
            return Err(refuse(format!(
                "entry {n} at t = {} s is beyond {MAX_TIME} s",
                e.time
            )));
        }
        if k > 0 && e.time <= entries[k - 1].time {
            return Err(refuse(format!(
                "entries must be ordered by strictly increasing time: entry {n} at t = {} s is \
                 not after entry {k} at t = {} s",
                e.time,
                entries[k - 1].time
            )));
        }
        check_target(limits, e.target)
            .map_err(|r| refuse(format!("entry {n} ({} s : {} m): {r}", e.time, e.target)))?;
        // With minimal timing each move's duration is known only once it is planned (when its
        // entry is due): more than MAX_STEPS moves at once are then a warning at that time.
        let first_overlapping = entries[..k].partition_point(|f| f.time <= e.time - big_t);
        if timing == Timing::Fixed && k + 1 - first_overlapping > MAX_STEPS {
            return Err(refuse(format!(
                "entry {n} at t = {} s: more than {MAX_STEPS} moves within planner.T = {big_t} s",
                e.time
            )));
        }
    }
    Ok(())
}

/// `x` (m) to 12 decimals, trailing zeros dropped: a target summed from amplitudes, shown
/// without its last-bit rounding.
fn short(x: f64) -> String {
    let s = format!("{x:.12}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// With a rate limit set on a plan that takes commands: measure the unit step's peaks now
/// (exit of initialization, a few ms) so that the first command's check of its combined
/// motion ([`warn_combined_limits`]) is the bound of about a microsecond, not this measurement.
pub fn prepare_limit_checks(chain: &MoveChain, limits: &DriveLimits) {
    if limits.any_rate() && !chain.minimal_commands() && chain.commands_allowed().is_ok() {
        chain.unit_step_rates();
    }
}

/// Commands the chain has taken so far (folded or held): the schedule entries and the values
/// of `cmd.position` that started a move.
pub fn taken(chain: &MoveChain) -> u64 {
    chain.state().folded_count + chain.state().steps.len() as u64
}

/// With `limits.*` set: one warning per limit that the combined planned cart motion exceeds
/// over the move of each command the chain took after its first `before`
/// ([`MoveChain::command_exceeds`]: the new move together with the moves still running at its
/// start, over `[t1, t1 + planner.T]`), naming the limit's parameter. The commands are not
/// changed (fixed timing: each move lasts `planner.T`). Nothing is evaluated without limits
/// or without new commands. Whether a limit was exceeded (`limits.exceeded` from then on).
pub fn warn_combined_limits(
    chain: &MoveChain,
    limits: &DriveLimits,
    before: u64,
    notes: &mut Notes,
) -> bool {
    let new = taken(chain).saturating_sub(before) as usize;
    if new == 0 || !(limits.any_rate() || limits.has_travel()) || chain.minimal_commands() {
        // Minimal moves respect the limits with the moves running with them by construction.
        return false;
    }
    let mut exceeded = false;
    let steps = &chain.state().steps;
    for s in &steps[steps.len().saturating_sub(new)..] {
        for e in chain.command_exceeds(s.start, limits) {
            exceeded = true;
            notes.warn(format!(
                "{} exceeded by the planned motion of the command at t = {} s (to {} m) with \
                 the moves running then (planner.timing = fixed, each move lasts planner.T = \
                 {} s): {e}",
                limit_parameter(e.limit),
                s.start,
                short(chain.status(s.start).target),
                chain.step_duration()
            ));
        }
    }
    exceeded
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_are_shown_without_their_last_bit() {
        assert_eq!(short(0.3 - 0.4), "-0.1");
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(2.0), "2");
        assert_eq!(short(-1e-14), "0");
    }

    #[test]
    fn entries_parse_with_blanks_and_a_trailing_separator() {
        let e = parse(" 0.5 : 0.1; 2:-0.25 ;3e0:1e-1;").unwrap();
        let pairs: Vec<(f64, f64)> = e.iter().map(|e| (e.time, e.target)).collect();
        assert_eq!(pairs, [(0.5, 0.1), (2.0, -0.25), (3.0, 0.1)]);
        assert!(parse("").unwrap().is_empty());
        for (bad, needle) in [
            ("1:0.1; 2", "entry 2 (\"2\")"),
            ("1:x", "target \"x\""),
            ("a:1", "time \"a\""),
            ("1:inf", "finite"),
            ("NaN:0", "finite"),
        ] {
            let m = parse(bad).unwrap_err().to_string();
            assert!(m.contains(SCHEDULE) && m.contains(needle), "{bad}: {m}");
        }
    }
}
