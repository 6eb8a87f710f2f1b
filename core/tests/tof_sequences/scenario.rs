//! Random TOF sample sequences for the jump-correction tests: segments of a board held still,
//! moving slowly or fast (bouncing off the edges of the working volume), or single independent poses,
//! joined by teleports, counter gaps, counter restarts and time gaps; seed noise or none; one-period
//! jumps (±1) on chosen channels of chosen rows.

use cobotsense_core::rng::Rng;
use cobotsense_core::ultrasonic::sound::speed_of_sound_m_s;
use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;
use cobotsense_core::ultrasonic::tof::{Layout, PAIRS};
use nalgebra::Isometry3;
use proptest::prelude::*;

/// The board's sample rate, Hz.
pub const RATE_HZ: f64 = 60.0;
/// Temperature of every sample, °C.
pub const TEMP_C: f64 = 20.0;
/// Seed 003's one-sigma noise of one distance, mm.
pub const SEED_NOISE_MM: f64 = 0.53;

/// Where the receiver may be, and how it may be tilted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Volume {
    /// |x|, |y| up to this, mm.
    pub half_width_mm: f64,
    pub z_mm: (f64, f64),
    pub roll_deg: (f64, f64),
    pub pitch_deg: (f64, f64),
}

impl Volume {
    /// The range of the solver's own noiseless property test: 80-700 mm out, 150 mm aside, ±40°.
    pub const ALL: Volume = Volume {
        half_width_mm: 150.0,
        z_mm: (80.0, 700.0),
        roll_deg: (140.0, 220.0),
        pitch_deg: (-40.0, 40.0),
    };
    /// Seed 003's working volume: 250-600 mm out, 100 mm aside, ±20° of tilt.
    pub const WORKING: Volume = Volume {
        half_width_mm: 100.0,
        z_mm: (250.0, 600.0),
        roll_deg: (160.0, 200.0),
        pitch_deg: (-20.0, 20.0),
    };
}

/// How the board moves during a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// One independent pose.
    Isolated,
    /// Held still (noise only).
    Still,
    /// Moving in a straight line at up to this speed, mm/s, turning at up to a tenth of it in °/s,
    /// bouncing off the edges of the volume (an instant reversal of that part of the motion).
    Moving(f64),
}

/// How a segment joins the previous one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Entry {
    /// Next counter value, next sample time: a joined log or a board carried elsewhere unseen.
    Teleport,
    /// The counter skips `lost` values, time runs on by as many samples.
    LostLines(u32),
    /// The counter restarts at `at` (a reconnect), time runs on.
    Restart(u32),
    /// Time jumps by this many seconds, the counter runs on.
    TimeGap(f64),
}

/// One jump: the channels of a row moved by a period, and in which direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpSpec {
    pub row: usize,
    /// Channel k jumps when bit k is set.
    pub channels: u16,
    /// Channel k jumps by +1 period when bit k is set, else by -1.
    pub upward: u16,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub motion: Motion,
    pub volume: Volume,
    pub entry: Entry,
    pub rows: usize,
    /// Start position (fractions of the volume) and angles (fractions of the ranges).
    pub start: [f64; 6],
    /// Direction of motion and of turning (any scale), and the fraction of the top speed.
    pub heading: [f64; 6],
    pub speed_fraction: f64,
    pub jumps: Vec<JumpSpec>,
}

/// A row: the truth, and the raw times with and without the injected jumps.
#[derive(Debug, Clone)]
pub struct Row {
    pub seq: u32,
    pub t_s: f64,
    pub truth: Isometry3<f64>,
    pub clean_times_us: [f64; PAIRS],
    pub times_us: [f64; PAIRS],
    pub jumped: [i32; PAIRS],
    pub motion: Motion,
    /// Rows since the segment began.
    pub index: usize,
}

/// Channels sharing one jump direction in a jump, at most.
pub fn largest_same_direction(jump: &JumpSpec) -> usize {
    let up = (jump.channels & jump.upward).count_ones() as usize;
    let down = (jump.channels & !jump.upward & 0x1ff).count_ones() as usize;
    up.max(down)
}

fn unit(value: f64) -> f64 {
    value.clamp(0.0, 1.0)
}

/// The pose for start fractions of `volume` (and any yaw).
fn start_pose(volume: &Volume, start: &[f64; 6]) -> ([f64; 3], [f64; 3]) {
    let within = |(low, high): (f64, f64), fraction: f64| low + unit(fraction) * (high - low);
    let width = (-volume.half_width_mm, volume.half_width_mm);
    (
        [
            within(width, start[0]),
            within(width, start[1]),
            within(volume.z_mm, start[2]),
        ],
        [
            within(volume.roll_deg, start[3]),
            within(volume.pitch_deg, start[4]),
            within((-180.0, 180.0), start[5]),
        ],
    )
}

/// Builds the rows of `segments` with distance noise `noise_mm` (its draws from `noise_seed`).
pub fn rows(layout: &Layout, segments: &[Segment], noise_mm: f64, noise_seed: u64) -> Vec<Row> {
    let speed_mm_us = speed_of_sound_m_s(TEMP_C) / 1000.0;
    let period_us = 1e6 / layout.carrier_hz;
    let mut noise = Rng::new(noise_seed);
    let mut rows = Vec::new();
    let (mut seq, mut t_s) = (0u32, 0.0);
    for segment in segments {
        match segment.entry {
            Entry::Teleport => {}
            Entry::LostLines(lost) => {
                seq = seq.wrapping_add(lost);
                t_s += f64::from(lost) / RATE_HZ;
            }
            Entry::Restart(at) => seq = at,
            Entry::TimeGap(gap_s) => t_s += gap_s,
        }
        let volume = segment.volume;
        let (mut xyz, mut rpy) = start_pose(&volume, &segment.start);
        let (top_speed, rows_here) = match segment.motion {
            Motion::Isolated => (0.0, 1),
            Motion::Still => (0.0, segment.rows),
            Motion::Moving(speed) => (speed, segment.rows),
        };
        let norm = segment.heading[..3]
            .iter()
            .map(|h| h * h)
            .sum::<f64>()
            .sqrt()
            .max(1e-9);
        let speed = top_speed * unit(segment.speed_fraction);
        let mut velocity: [f64; 3] = std::array::from_fn(|a| segment.heading[a] / norm * speed);
        let mut turning: [f64; 3] =
            std::array::from_fn(|a| segment.heading[3 + a].clamp(-1.0, 1.0) * speed / 10.0);
        for index in 0..rows_here {
            let truth = pose_from_xyz_rpy(xyz, rpy);
            let clean_times_us =
                distances_at_mm(layout, &truth).map(|d| (d + noise.normal() * noise_mm) / speed_mm_us);
            let mut jumped = [0; PAIRS];
            for jump in segment.jumps.iter().filter(|j| j.row == index) {
                for (k, periods) in jumped.iter_mut().enumerate() {
                    if jump.channels >> k & 1 == 1 {
                        *periods = if jump.upward >> k & 1 == 1 { 1 } else { -1 };
                    }
                }
            }
            let times_us = std::array::from_fn(|k| clean_times_us[k] + f64::from(jumped[k]) * period_us);
            rows.push(Row {
                seq,
                t_s,
                truth,
                clean_times_us,
                times_us,
                jumped,
                motion: segment.motion,
                index,
            });
            seq = seq.wrapping_add(1);
            t_s += 1.0 / RATE_HZ;
            for a in 0..3 {
                xyz[a] += velocity[a] / RATE_HZ;
                rpy[a] += turning[a] / RATE_HZ;
            }
            let width = (-volume.half_width_mm, volume.half_width_mm);
            let bounds = [width, width, volume.z_mm];
            let angle_bounds = [
                volume.roll_deg,
                volume.pitch_deg,
                (f64::NEG_INFINITY, f64::INFINITY),
            ];
            for a in 0..3 {
                if !(bounds[a].0..=bounds[a].1).contains(&xyz[a]) {
                    velocity[a] = -velocity[a];
                }
                if !(angle_bounds[a].0..=angle_bounds[a].1).contains(&rpy[a]) {
                    turning[a] = -turning[a];
                }
            }
        }
    }
    rows
}

fn entry() -> impl Strategy<Value = Entry> {
    prop_oneof![
        3 => Just(Entry::Teleport),
        1 => (2u32..1000).prop_map(Entry::LostLines),
        1 => (0u32..3).prop_map(Entry::Restart),
        1 => (0.2f64..5.0).prop_map(Entry::TimeGap),
    ]
}

fn motion() -> impl Strategy<Value = Motion> {
    prop_oneof![
        1 => Just(Motion::Isolated),
        1 => Just(Motion::Still),
        1 => Just(Motion::Moving(150.0)),
        1 => Just(Motion::Moving(400.0)),
    ]
}

/// Jumps on any channels with either sign, one jump per row at most, except that no direction is
/// shared by five or more channels (a shift common to most channels plus a few the other way, which
/// cannot be told from the board moving a period) unless the board is still and has been for
/// [`STILL_ROWS_BEFORE_MAJORITY`] jump-free rows.
fn jumps(motion: Motion, rows: usize) -> impl Strategy<Value = Vec<JumpSpec>> {
    let rows = if motion == Motion::Isolated { 1 } else { rows };
    proptest::collection::vec((0..rows, 1u16..512, 0u16..512), 0..=rows.min(12)).prop_map(move |specs| {
        let mut specs: Vec<JumpSpec> = specs
            .into_iter()
            .map(|(row, channels, upward)| JumpSpec {
                row,
                channels,
                upward,
            })
            .collect();
        specs.sort_by_key(|jump| jump.row);
        specs.dedup_by_key(|jump| jump.row);
        let mut previous_row: Option<usize> = None;
        for jump in &mut specs {
            let quiet_before = previous_row.is_none_or(|row| jump.row >= row + STILL_ROWS_BEFORE_MAJORITY);
            let told_from_motion =
                motion == Motion::Still && jump.row >= STILL_ROWS_BEFORE_MAJORITY && quiet_before;
            while !told_from_motion && largest_same_direction(jump) >= 5 {
                // Drop the highest channel until no direction holds a majority.
                jump.channels &= !(1 << (15 - jump.channels.leading_zeros()));
            }
            previous_row = Some(jump.row);
        }
        specs
    })
}

/// Jump-free rows a still board must have had before a jump shared by most channels: the solver
/// calls a board still only with a full history (8 samples), and a flagged row can empty it.
pub const STILL_ROWS_BEFORE_MAJORITY: usize = 12;

fn segment() -> impl Strategy<Value = Segment> {
    (
        motion(),
        entry(),
        2usize..40,
        proptest::array::uniform6(0.0f64..1.0),
        proptest::array::uniform6(-1.0f64..1.0),
        0.0f64..1.0,
    )
        .prop_flat_map(|(motion, entry, rows, start, heading, speed_fraction)| {
            jumps(motion, rows).prop_map(move |jumps| Segment {
                motion,
                volume: Volume::ALL,
                entry,
                rows,
                start,
                heading,
                speed_fraction,
                jumps,
            })
        })
}

pub fn segments() -> impl Strategy<Value = Vec<Segment>> {
    proptest::collection::vec(segment(), 1..8)
}
