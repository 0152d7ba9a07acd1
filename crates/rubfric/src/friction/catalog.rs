//! The catalog of friction models: each model's [`ModelEntry`] (name, summary, inputs,
//! contributions, diagnostics, options, how to prepare it) by name.
//!
//! A model lives in one folder, `friction/<model>/`: its physics, its options and its
//! entry (`entry.rs`). It joins the product with one line in [`product_models`]; the
//! scenario runner, `rubfric friction`, `rubfric run`'s default example, `--list-models`
//! and the conformance tests (`tests/conformance.rs`) take every model from this list, so
//! nothing else changes when a model is added.

use super::options::{ModelOptions, OptionSpec};
use super::{FrictionError, FrictionModel};
use crate::io::text::{line_of, Spanned};
use crate::material::Compound;
use crate::surface::input::Surface;
use std::fmt;

/// Builds a prepared model from its options, the compound and the surface.
pub type BuildFn =
    fn(&ModelOptions, &Compound, &Surface) -> Result<Box<dyn FrictionModel>, FrictionError>;

/// Makes a [`ModelBuilder`] for one compound-surface pair.
pub type BuilderFn = for<'a> fn(&'a Compound, &'a Surface) -> Box<dyn ModelBuilder + 'a>;

/// A model prepared many times for one compound-surface pair with different options (the
/// trial parameters of a fit), keeping between preparations what does not depend on the
/// options. Each model it builds equals the entry's [`ModelEntry::build`] of the same
/// options, compound and surface to the last bit.
///
/// One builder serves preparations running in parallel on the rayon pool (a fit's Jacobian
/// columns, the instances and perturbed models of a scenario's plan). What it keeps behind
/// a once-initialised cell must be computed without rayon work: a thread waiting inside
/// the initialiser for a parallel job may be handed another preparation, which would wait
/// on the same cell.
pub trait ModelBuilder: Send + Sync {
    /// The model prepared with `options`.
    fn build(&self, options: &ModelOptions) -> Result<Box<dyn FrictionModel>, FrictionError>;
}

/// The builder of an entry that keeps nothing: each model is prepared from scratch.
struct PlainBuilder<'a> {
    build: BuildFn,
    compound: &'a Compound,
    surface: &'a Surface,
}

impl ModelBuilder for PlainBuilder<'_> {
    fn build(&self, options: &ModelOptions) -> Result<Box<dyn FrictionModel>, FrictionError> {
        (self.build)(options, self.compound, self.surface)
    }
}

/// A model of the catalog: what it is, what it needs and gives, and how to prepare it.
#[derive(Clone, Copy)]
pub struct ModelEntry {
    /// Name in files and on the command line; equal to [`FrictionModel::name`].
    pub name: &'static str,
    /// One line saying what the model is.
    pub summary: &'static str,
    /// The inputs it needs beyond the operating conditions, one line each (for
    /// `--list-models` and for the error when one is missing).
    pub requires: &'static [&'static str],
    /// Names of its contributions (output columns `mu_<name>`), as its prepared models
    /// declare them.
    pub contributions: &'static [&'static str],
    /// Names of its diagnostics (output columns, with unit suffixes).
    pub diagnostics: &'static [&'static str],
    /// `true` for a model of static friction: it takes standstill times, and a velocity of
    /// zero with one (the breakloose friction after that dwell).
    pub static_friction: bool,
    /// The options it accepts (anything else is an error).
    pub options: &'static [OptionSpec],
    /// A scenario fragment on which the model runs: `compound = ...`, a `[surface]` table
    /// and its `[models.<name>]` table, with no `[conditions]` (the conformance tests add
    /// their grid of extreme conditions to it; users may start from it).
    pub example: &'static str,
    /// Prepares the model.
    pub build: BuildFn,
    /// A builder that keeps the option-independent part of the preparation between
    /// preparations ([`ModelBuilder`]); `None` for a model whose preparation is cheap
    /// ([`Self::builder`] then prepares from scratch each time).
    pub builder: Option<BuilderFn>,
}

impl fmt::Debug for ModelEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ModelEntry")
            .field("name", &self.name)
            .field("options", &self.options)
            .finish()
    }
}

impl ModelEntry {
    /// A builder of this model for `compound` and `surface`: the entry's own
    /// ([`Self::builder`]), or one that calls [`Self::build`] each time.
    pub fn builder<'a>(
        &self,
        compound: &'a Compound,
        surface: &'a Surface,
    ) -> Box<dyn ModelBuilder + 'a> {
        match self.builder {
            Some(make) => make(compound, surface),
            None => Box::new(PlainBuilder {
                build: self.build,
                compound,
                surface,
            }),
        }
    }

    /// The spec of option `name`, if the model has it.
    pub fn option(&self, name: &str) -> Option<&'static OptionSpec> {
        self.options.iter().find(|o| o.name == name)
    }

    /// Validates a table of options (`[models.NAME]` of a scenario), reporting the dotted
    /// key `prefix.option` and the line of an unknown option or a bad value.
    pub fn validate(
        &self,
        text: &str,
        prefix: &str,
        table: &[(Spanned<String>, Spanned<toml::Value>)],
    ) -> Result<ModelOptions, crate::io::text::TomlError> {
        let given: Vec<(&str, &toml::Value)> = table
            .iter()
            .map(|(k, v)| (k.get_ref().as_str(), v.get_ref()))
            .collect();
        self.options_from(&given).map_err(|e| {
            let (key, value) = &table[e.index];
            let at = if e.at_value {
                value.span().start
            } else {
                key.span().start
            };
            crate::io::text::TomlError {
                line: line_of(text, at),
                key: format!("{prefix}.{}", e.option),
                message: e.message,
            }
        })
    }

    /// Validates options given as (name, TOML value) pairs, as [`Self::validate`] does a
    /// scenario's table (the same checks, the same messages): an unknown option, a value
    /// of the wrong kind or outside its range, an option without effect beside the others.
    pub fn options_from(
        &self,
        given: &[(&str, &toml::Value)],
    ) -> Result<ModelOptions, OptionError> {
        let mut options = ModelOptions::new();
        for (index, &(name, value)) in given.iter().enumerate() {
            let error = |at_value: bool, message: String| OptionError {
                index,
                option: name.to_string(),
                at_value,
                message,
            };
            let spec = self.option(name).ok_or_else(|| {
                error(
                    false,
                    format!(
                        "unknown option of model '{}'; it accepts: {}",
                        self.name,
                        self.option_list()
                    ),
                )
            })?;
            let v = spec.convert(value).map_err(|m| error(true, m))?;
            options.set(name, v);
        }
        // an option that has no effect with the others given is an error at its key
        for (index, &(name, _)) in given.iter().enumerate() {
            let Some(condition) = self.option(name).and_then(|spec| spec.only_with) else {
                continue;
            };
            if let Some(message) = condition.refusal(name, options.text(condition.option)) {
                return Err(OptionError {
                    index,
                    option: name.to_string(),
                    at_value: false,
                    message,
                });
            }
        }
        Ok(options)
    }

    /// The accepted options as a comma-separated list, or "no options".
    pub fn option_list(&self) -> String {
        if self.options.is_empty() {
            "no options".into()
        } else {
            self.options
                .iter()
                .map(|o| o.name)
                .collect::<Vec<_>>()
                .join(", ")
        }
    }
}

/// An option [`ModelEntry::options_from`] refuses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{option}: {message}")]
pub struct OptionError {
    /// Position of the option in the list given.
    pub index: usize,
    /// Its name.
    pub option: String,
    /// `true` when the value is at fault, `false` for the name (unknown, without effect).
    pub at_value: bool,
    /// What is wrong.
    pub message: String,
}

/// Why a model cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CatalogError {
    /// No model of that name.
    #[error("unknown model '{name}'; models in this build: {available}")]
    UnknownModel { name: String, available: String },
    /// The model refused its inputs.
    #[error("model '{name}': {source}")]
    Build { name: String, source: FrictionError },
}

/// Friction models by name.
#[derive(Debug, Clone, Default)]
pub struct Catalog {
    entries: Vec<ModelEntry>,
}

impl Catalog {
    /// The models shipped with rubfric ([`product_models`]).
    pub fn product() -> Self {
        Self {
            entries: product_models(),
        }
    }

    /// A registry of the given entries (tests, plug-ins).
    pub fn from_entries(entries: Vec<ModelEntry>) -> Self {
        Self { entries }
    }

    /// Adds an entry, replacing one of the same name.
    pub fn with(mut self, entry: ModelEntry) -> Self {
        self.entries.retain(|e| e.name != entry.name);
        self.entries.push(entry);
        self
    }

    /// The entry `name`.
    pub fn get(&self, name: &str) -> Result<&ModelEntry, CatalogError> {
        self.entries
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| CatalogError::UnknownModel {
                name: name.to_string(),
                available: self.available(),
            })
    }

    /// Every entry, in registration order.
    pub fn entries(&self) -> &[ModelEntry] {
        &self.entries
    }

    /// Model names, comma-separated, or "none yet".
    pub fn available(&self) -> String {
        if self.entries.is_empty() {
            "none yet".into()
        } else {
            self.entries
                .iter()
                .map(|e| e.name)
                .collect::<Vec<_>>()
                .join(", ")
        }
    }

    /// Prepares model `name` with validated `options` for a compound-surface pair.
    pub fn build(
        &self,
        name: &str,
        options: &ModelOptions,
        compound: &Compound,
        surface: &Surface,
    ) -> Result<Box<dyn FrictionModel>, CatalogError> {
        let entry = self.get(name)?;
        (entry.build)(options, compound, surface).map_err(|source| CatalogError::Build {
            name: name.to_string(),
            source,
        })
    }
}

/// The friction models shipped with rubfric, one line per model (see the module
/// documentation).
pub fn product_models() -> Vec<ModelEntry> {
    vec![
        super::persson::entry::entry(),
        super::kluppel::entry::entry(),
        super::greta::entry::entry(),
        super::kaiser::entry::entry(),
        super::farroni::entry::entry(),
        #[cfg(feature = "toy-model")]
        super::toy::entry(),
    ]
}

/// Prepares a product model by name: `build_model("persson", &options, &compound, &surface)`.
pub fn build_model(
    name: &str,
    options: &ModelOptions,
    compound: &Compound,
    surface: &Surface,
) -> Result<Box<dyn FrictionModel>, CatalogError> {
    Catalog::product().build(name, options, compound, surface)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_model_lists_what_exists() {
        let r = Catalog::from_entries(Vec::new());
        let e = r.get("persson").unwrap_err().to_string();
        assert!(
            e.contains("unknown model 'persson'") && e.contains("none yet"),
            "{e}"
        );
        let names: Vec<&str> = Catalog::product()
            .entries()
            .iter()
            .map(|e| e.name)
            .collect();
        let e = Catalog::product().get("magic").unwrap_err().to_string();
        assert!(e.contains(&names.join(", ")), "{e}");
    }
}
