//! A range per region: each path's run-out model from its own `range`
//! attribute, else from the polygon of `--ranges` its top lies in, else
//! the run's own range where the run names one (docs/guide.md, "A range
//! per region").

use crate::app::error::{fatal, FatalError};
use crate::app::job::{fitted_gumbel, fitted_regression, gumbel_model, has_band, Job};
use crate::io::input::paths::VectorFeature;
use crate::io::input::range_areas::{self, RangeAreas};
use crate::outcome::{error::RangeOverlap, PathError};
use crate::science::analysis::{Config, RunoutModel};
use crate::science::ranges;
use geo::Coord;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// The ranges of a run, each resolved once into its science settings.
pub struct Ranges {
    /// The polygons, where --ranges was given.
    areas: Option<RangeAreas>,
    /// Each range named (by a polygon or a path), as named: its settings,
    /// or why the name does not resolve (a path's error).
    by_name: BTreeMap<String, Result<Named, String>>,
    /// Paths in no polygon take the run's range.
    fallback: bool,
}

/// Where a path's range comes from, chosen in the plan.
#[derive(Debug, Clone, PartialEq)]
pub enum RangeChoice {
    /// The run's own range.
    Run,
    /// A range by name: the path's own `range`, or its region's.
    Named(String),
}

/// A path's range with either end of its line as its top.
#[derive(Debug, Clone, PartialEq)]
pub struct PathRange {
    pub first: Result<RangeChoice, PathError>,
    pub last: Result<RangeChoice, PathError>,
}

impl PathRange {
    /// The range of the path turned to run downhill: its last vertex as
    /// drawn is its top where it was `reversed`.
    pub fn with_top(&self, reversed: bool) -> &Result<RangeChoice, PathError> {
        if reversed {
            &self.last
        } else {
            &self.first
        }
    }
}

/// A range resolved: its settings and its model in words.
struct Named {
    config: Config,
    words: String,
}

/// What a range's name names: one of the ranges and regression sets
/// runout knows (`runout ranges`), or a fit.json file of `runout fit`,
/// named relative to the folder of the layer that names it.
#[derive(Debug, Clone, PartialEq)]
pub enum RangeSource<'a> {
    Known(&'a str),
    FitFile(std::path::PathBuf),
}

impl<'a> RangeSource<'a> {
    /// `name` as a layer in `base` gives it: a name ending in `.json` is a file.
    ///
    /// ```
    /// use runout::app::ranges::RangeSource;
    /// use std::path::Path;
    /// let data = Path::new("data");
    /// assert_eq!(RangeSource::of("western-norway", data), RangeSource::Known("western-norway"));
    /// let file = data.join("south").join("Fit.JSON");
    /// assert_eq!(RangeSource::of("south/Fit.JSON", data), RangeSource::FitFile(file));
    /// ```
    pub fn of(name: &'a str, base: &Path) -> RangeSource<'a> {
        if name.to_ascii_lowercase().ends_with(".json") {
            RangeSource::FitFile(crate::io::input::in_folder(base, Path::new(name)))
        } else {
            RangeSource::Known(name)
        }
    }
}

/// A range name, resolved in the kind of the run's model: for a Gumbel run
/// a preset or a fit.json's Gumbel range (with its bootstrap), for a
/// regression run a regression set or a fit.json's regression. A fit file
/// is named relative to `base`.
pub fn resolve(name: &str, base: &Path, run: &RunoutModel) -> Result<RunoutModel, String> {
    let source = RangeSource::of(name, base);
    let words = |e: FatalError| e.to_string();
    match run {
        RunoutModel::Gumbel { probabilities, .. } => {
            if let Some(preset) = ranges::range(name) {
                return gumbel_model(preset.name.into(), preset.gumbel, probabilities.clone(), Vec::new())
                    .map_err(words);
            }
            if let RangeSource::FitFile(file) = &source {
                let (_, distribution, resampled) = fitted_gumbel(file).map_err(words)?;
                return gumbel_model(name.into(), distribution, probabilities.clone(), resampled).map_err(words);
            }
            if ranges::regression(name).is_some() {
                return Err(format!(
                    "is an alpha-beta regression, and this run's model is gumbel: name Gumbel ranges ({}) or fit.json files, or run with --model {name}",
                    preset_names()
                ));
            }
            Err(format!("is no range: known ranges are {} (runout ranges), or name a fit.json file", preset_names()))
        }
        RunoutModel::Regression { .. } => {
            if let Some(set) = ranges::regression(name) {
                return Ok(RunoutModel::Regression { name: set.name.into(), coefficients: set.coefficients });
            }
            if let RangeSource::FitFile(file) = &source {
                let coefficients = fitted_regression(file).map_err(words)?;
                return Ok(RunoutModel::Regression { name: name.into(), coefficients });
            }
            let sets: Vec<&str> = ranges::REGRESSIONS.iter().map(|r| r.name).collect();
            Err(format!(
                "is no alpha-beta regression of this run's kind: known sets are {} (runout ranges), or name a fit.json file{}",
                sets.join(", "),
                if ranges::range(name).is_some() { "; it is a Gumbel range: run with --model gumbel" } else { "" }
            ))
        }
    }
}

fn preset_names() -> String {
    ranges::RANGES.iter().map(|r| r.name).collect::<Vec<_>>().join(", ")
}

impl Ranges {
    /// The ranges named by the polygons of --ranges and by the paths'
    /// `range` attributes; None where neither names one. A polygon's range
    /// that does not resolve stops the run (the layer is at fault); a
    /// path's is that path's error.
    pub fn read(
        job: &Job,
        features: &[VectorFeature],
        dem: &crate::io::input::dem::DemInfo,
    ) -> Result<Option<Ranges>, FatalError> {
        let areas = match &job.ranges {
            Some((source, layer)) => Some(range_areas::read(source, layer.as_deref(), &dem.srs())?),
            None => None,
        };
        if areas.is_none() && features.iter().all(|f| f.range.is_none()) {
            return Ok(None);
        }
        // A fit file's range says its N and r.
        let named = |name: &str, base: &Path, model: RunoutModel| -> Result<Named, String> {
            let words = match RangeSource::of(name, base) {
                RangeSource::FitFile(file) => {
                    crate::app::job::with_fit_note(model.describe(), &file, &model).map_err(|e| e.to_string())?
                }
                RangeSource::Known(_) => model.describe(),
            };
            Ok(Named { config: Config { model, ..job.science.clone() }, words })
        };
        let mut by_name = BTreeMap::new();
        if let Some(a) = &areas {
            let base = Path::new(&a.source).parent().unwrap_or(Path::new(""));
            for area in &a.areas {
                if by_name.contains_key(&area.range) {
                    continue;
                }
                let model = resolve(&area.range, base, &job.science.model).map_err(|why| {
                    fatal(format!(
                        "ranges layer {}: polygon {} names the range '{}', which {why}",
                        a.source, area.id, area.range
                    ))
                })?;
                let resolved = named(&area.range, base, model)
                    .map_err(|why| fatal(format!("ranges layer {}: polygon {}: {why}", a.source, area.id)))?;
                by_name.insert(area.range.clone(), Ok(resolved));
            }
        }
        let base = Path::new(&job.inputs.paths).parent().unwrap_or(Path::new(""));
        for name in features.iter().filter_map(|f| f.range.as_ref()) {
            if !by_name.contains_key(name) {
                let resolved = resolve(name, base, &job.science.model).and_then(|m| named(name, base, m));
                by_name.insert(name.clone(), resolved);
            }
        }
        Ok(Some(Ranges { areas, by_name, fallback: job.names_range }))
    }

    /// Where a path's range comes from: its own `range`, else the polygon
    /// its top lies in, else the run's.
    pub fn choose(&self, own: Option<&str>, top: Coord<f64>) -> Result<RangeChoice, PathError> {
        if let Some(name) = own {
            return match &self.by_name[name] {
                Ok(_) => Ok(RangeChoice::Named(name.to_string())),
                Err(why) => Err(PathError::UnknownRange { name: name.to_string(), why: why.clone() }),
            };
        }
        let Some(areas) = &self.areas else { return Ok(RangeChoice::Run) };
        let holding = areas.holding(top);
        match holding.as_slice() {
            [] if self.fallback => Ok(RangeChoice::Run),
            [] => Err(PathError::NoRange { x: top.x, y: top.y, layer: areas.source.clone() }),
            [first, rest @ ..] => {
                if let Some(other) = rest.iter().find(|a| a.range != first.range) {
                    return Err(PathError::TwoRanges(Box::new(RangeOverlap {
                        first: first.id.clone(),
                        first_range: first.range.clone(),
                        second: other.id.clone(),
                        second_range: other.range.clone(),
                    })));
                }
                Ok(RangeChoice::Named(first.range.clone()))
            }
        }
    }

    /// Each path's range for either end of its line as its top, chosen
    /// once in the plan: which end is the top the DEM says in the path's
    /// own stage. Paths without a line have none.
    pub fn plan(&self, features: &[VectorFeature]) -> HashMap<usize, PathRange> {
        features
            .iter()
            .filter_map(|f| {
                let line = f.coords.as_ref().ok().filter(|c| !c.is_empty())?;
                let own = f.range.as_deref();
                let (first, last) = (self.choose(own, line[0]), self.choose(own, line[line.len() - 1]));
                Some((f.index, PathRange { first, last }))
            })
            .collect()
    }

    /// A chosen range by name, its settings and its words.
    pub fn resolve<'a>(
        &'a self,
        job: &'a Job,
        choice: &RangeChoice,
    ) -> Result<(String, &'a Config, &'a str), PathError> {
        match choice {
            RangeChoice::Run => Ok(job.own_range()),
            RangeChoice::Named(name) => match self.by_name.get(name) {
                Some(Ok(c)) => Ok((name.clone(), &c.config, c.words.as_str())),
                _ => Err(PathError::Internal(format!("the range '{name}' was chosen but not resolved"))),
            },
        }
    }

    /// The polygons of --ranges, where given.
    pub fn areas(&self) -> Option<&RangeAreas> {
        self.areas.as_ref()
    }

    /// Some range of the run has the bootstrap's fits: its run-outs have a band.
    pub fn any_band(&self) -> bool {
        self.by_name.values().flatten().any(|c| has_band(&c.config.model))
    }

    /// The ranges named, for the run's summary.
    pub fn describe(&self) -> String {
        let names: Vec<&str> = self.by_name.keys().map(String::as_str).collect();
        match &self.areas {
            Some(a) => format!("a range per region from {}: {}", a.source, names.join(", ")),
            None => format!("a range per path attribute: {}", names.join(", ")),
        }
    }
}

impl Job {
    /// The run's own range, by name, its settings and its words.
    pub fn own_range(&self) -> (String, &Config, &str) {
        (self.science.model.range_name().to_string(), &self.science, self.range_words.as_str())
    }

    /// This job as its ranges make it: a run-out band where some range
    /// has the bootstrap's fits, and the ranges named in the model's words.
    /// Called once, by `engine::prepare`, which hands out the finished plan.
    pub(crate) fn with_ranges(mut self, ranges: Option<&Ranges>) -> Job {
        if let Some(r) = ranges {
            if r.any_band() {
                if let Some(c) = &mut self.outputs.columns {
                    c.band = true;
                }
            }
            self.outputs.model_words = format!("{}; {}", self.outputs.model_words, r.describe());
        }
        self
    }
}
