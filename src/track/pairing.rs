//! Streaming pairing of two pixel logs by their sync frames (docs/design.md §3).
//!
//! A camera-1 frame `f` and a camera-2 frame `g` show the same instant when
//! `f - sync1 == g - sync2`; that difference is the pair's key. Both logs are
//! sorted (the reader checks), so a merge join pairs them with one look-ahead
//! row each.

use super::interpolate::InterpPairing;
use crate::io::CsvError;
use crate::pixel_log::{PixelLogReader, PixelObs};
use crate::track::PairKind;
use std::io::BufRead;

/// Two observations of one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// Frames since the sync light went off.
    pub key: i64,
    /// Camera 1's observation.
    pub obs1: PixelObs,
    /// Camera 2's observation (interpolated unless `kind` is exact).
    pub obs2: PixelObs,
    /// How camera 2's observation was found.
    pub kind: PairKind,
    /// Camera 2's image velocity at the instant, px per frame, when the
    /// pairing interpolates (see [`super::interpolate::Interpolated`]).
    pub velocity2_px_per_frame: Option<[f64; 2]>,
}

/// What the join has seen so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PairCounts {
    /// Camera-1 detections read.
    pub seen1: usize,
    /// Camera-2 detections read.
    pub seen2: usize,
    /// Camera-1 detections without a partner.
    pub only1: usize,
    /// Camera-2 detections without a partner.
    pub only2: usize,
}

/// A merge join over two pixel logs.
pub struct Pairing<R1, R2> {
    log1: PixelLogReader<R1>,
    log2: PixelLogReader<R2>,
    sync1: i64,
    sync2: i64,
    head1: Option<PixelObs>,
    head2: Option<PixelObs>,
    started: bool,
    counts: PairCounts,
}

impl<R1: BufRead, R2: BufRead> Pairing<R1, R2> {
    /// Join `log1` and `log2` with the given sync frames.
    pub fn new(log1: PixelLogReader<R1>, log2: PixelLogReader<R2>, sync1: i64, sync2: i64) -> Self {
        Pairing {
            log1,
            log2,
            sync1,
            sync2,
            head1: None,
            head2: None,
            started: false,
            counts: PairCounts::default(),
        }
    }

    fn advance1(&mut self) -> Result<(), CsvError> {
        self.head1 = self.log1.next_obs()?;
        self.counts.seen1 += usize::from(self.head1.is_some());
        Ok(())
    }

    fn advance2(&mut self) -> Result<(), CsvError> {
        self.head2 = self.log2.next_obs()?;
        self.counts.seen2 += usize::from(self.head2.is_some());
        Ok(())
    }

    /// The next pair in key order, or `None` when either log is exhausted
    /// (the rest of the other is counted as unpaired).
    pub fn next_pair(&mut self) -> Result<Option<Pair>, CsvError> {
        if !self.started {
            self.started = true;
            self.advance1()?;
            self.advance2()?;
        }
        loop {
            match (self.head1, self.head2) {
                (Some(a), Some(b)) => {
                    let k1 = a.frame.saturating_sub(self.sync1);
                    let k2 = b.frame.saturating_sub(self.sync2);
                    if k1 == k2 {
                        self.advance1()?;
                        self.advance2()?;
                        return Ok(Some(Pair {
                            key: k1,
                            obs1: a,
                            obs2: b,
                            kind: PairKind::Exact,
                            velocity2_px_per_frame: None,
                        }));
                    } else if k1 < k2 {
                        self.counts.only1 += 1;
                        self.advance1()?;
                    } else {
                        self.counts.only2 += 1;
                        self.advance2()?;
                    }
                }
                (Some(_), None) => {
                    self.counts.only1 += 1;
                    self.advance1()?;
                }
                (None, Some(_)) => {
                    self.counts.only2 += 1;
                    self.advance2()?;
                }
                (None, None) => return Ok(None),
            }
        }
    }

    /// Counts so far (complete once [`Pairing::next_pair`] returned `None`).
    pub fn counts(&self) -> PairCounts {
        self.counts
    }
}

/// Whole-frame pairing (integer syncs: today's merge join) or fractional
/// ([`InterpPairing`]).
pub enum PairSource<R1, R2> {
    /// Both syncs whole frames.
    Whole(Pairing<R1, R2>),
    /// A fractional sync.
    Fractional(InterpPairing<R1, R2>),
}

impl<R1: BufRead, R2: BufRead> PairSource<R1, R2> {
    /// The pairing for the syncs: the merge join when both are whole frames
    /// (in range of `i64`, checked by the caller) and no image velocity is
    /// wanted, else interpolation (which also gives camera 2's velocity).
    pub fn new(
        log1: PixelLogReader<R1>,
        log2: PixelLogReader<R2>,
        sync1: f64,
        sync2: f64,
        want_velocity: bool,
    ) -> Self {
        if sync1.fract() == 0.0 && sync2.fract() == 0.0 && !want_velocity {
            PairSource::Whole(Pairing::new(log1, log2, sync1 as i64, sync2 as i64))
        } else {
            PairSource::Fractional(InterpPairing::new(log1, log2, sync1, sync2))
        }
    }

    /// The next pair (see [`Pairing::next_pair`], [`InterpPairing::next_pair`]).
    pub fn next_pair(&mut self) -> Result<Option<Pair>, CsvError> {
        match self {
            PairSource::Whole(p) => p.next_pair(),
            PairSource::Fractional(p) => p.next_pair(),
        }
    }

    /// Counts so far.
    pub fn counts(&self) -> PairCounts {
        match self {
            PairSource::Whole(p) => p.counts(),
            PairSource::Fractional(p) => p.counts(),
        }
    }
}
