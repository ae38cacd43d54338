//! What a command can fail with: the library's typed errors, and the file a write or a
//! figure could not go to. Each displays as the message the command prints.

use plotters::drawing::DrawingAreaErrorKind;
use regenblend::cosim::CoSimError;
use regenblend::machine::LossMapError;
use regenblend::params::{ParamError, Problems};
use regenblend::schedule::ScheduleError;
use regenblend_package::archive::ArchiveError;
use regenblend_package::fmu::PackageError;
use std::fmt;
use std::path::PathBuf;

/// A command's failure.
#[derive(Debug)]
pub enum CliError {
    /// A parameter file that could not be read or used.
    Params(ParamError),
    /// A car file that could not be read or used (file, line, key and value named).
    Car(regenblend::car::CarError),
    /// A parameter set the command derived that breaks its bounds (the sweep's cases).
    Problems(Problems),
    /// A schedule that could not be read.
    Schedule(ScheduleError),
    /// The co-simulation model could not be built or run.
    CoSim(CoSimError),
    /// The vehicle FMU's model refused the car's parameters.
    Vehicle(regenblend_vehicle_fmu::error::ModelError),
    /// The loss map could not be built.
    LossMap(LossMapError),
    /// A file or folder that could not be read or written.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A command-line argument the command needs and was not given.
    MissingArgument(&'static str),
    /// `regenblend fmu`'s template archive: not found, or not this build's.
    Template(TemplateError),
    /// A parameterised FMU's files that could not be written from its parameter set.
    Package(PackageError),
    /// An archive that could not be packed.
    Archive(ArchiveError),
    /// A figure that could not be drawn to its file.
    Plot {
        path: PathBuf,
        source: DrawingAreaErrorKind<std::io::Error>,
    },
    /// Rows that could not be written as JSON.
    Json(serde_json::Error),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Params(e) => write!(f, "{e}"),
            CliError::Car(e) => write!(f, "{e}"),
            CliError::Problems(e) => write!(f, "{e}"),
            CliError::Schedule(e) => write!(f, "{e}"),
            CliError::CoSim(e) => write!(f, "{e}"),
            CliError::Vehicle(e) => write!(f, "vehicle FMU: {e}"),
            CliError::LossMap(e) => write!(f, "{e}"),
            CliError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            CliError::MissingArgument(what) => write!(f, "{what}"),
            CliError::Template(e) => write!(f, "{e}"),
            CliError::Package(e) => write!(f, "{e}"),
            CliError::Archive(e) => write!(f, "{e}"),
            CliError::Plot { path, source } => write!(f, "{}: {source}", path.display()),
            CliError::Json(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CliError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CliError::Params(e) => Some(e),
            CliError::Car(e) => Some(e),
            CliError::Problems(e) => Some(e),
            CliError::Schedule(e) => Some(e),
            CliError::CoSim(e) => Some(e),
            CliError::Vehicle(e) => Some(e),
            CliError::LossMap(e) => Some(e),
            CliError::Io { source, .. } => Some(source),
            CliError::MissingArgument(_) | CliError::Template(_) => None,
            CliError::Package(e) => Some(e),
            CliError::Archive(e) => Some(e),
            CliError::Plot { source, .. } => Some(source),
            CliError::Json(e) => Some(e),
        }
    }
}

macro_rules! from {
    ($($variant:ident($ty:ty)),+) => {
        $(impl From<$ty> for CliError {
            fn from(e: $ty) -> Self {
                CliError::$variant(e)
            }
        })+
    };
}

from!(
    Params(ParamError),
    Car(regenblend::car::CarError),
    Problems(Problems),
    Schedule(ScheduleError),
    CoSim(CoSimError),
    Vehicle(regenblend_vehicle_fmu::error::ModelError),
    LossMap(LossMapError),
    Template(TemplateError),
    Package(PackageError),
    Archive(ArchiveError),
    Json(serde_json::Error)
);

/// Why `regenblend fmu` has no template archive to take the binaries from.
#[derive(Debug)]
pub enum TemplateError {
    /// None given and none beside the executable's target folder.
    NotFound,
    /// The archive holds no modelDescription.xml.
    NoModelDescription(PathBuf),
    /// The archive's GUID or instantiation token is not this build's interface.
    OtherInterface {
        path: PathBuf,
        attribute: &'static str,
        expected: String,
    },
}

impl fmt::Display for TemplateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TemplateError::NotFound => write!(
                f,
                "no template archive: pass --from RegenBlend.fmu (`cargo build --release` \
                 packs target/fmu/RegenBlend.fmu)"
            ),
            TemplateError::NoModelDescription(path) => {
                write!(f, "{}: no modelDescription.xml", path.display())
            }
            TemplateError::OtherInterface {
                path,
                attribute,
                expected,
            } => write!(
                f,
                "{}: its {attribute} is not {expected}, this tool's interface: pack it from \
                 the same build",
                path.display()
            ),
        }
    }
}
