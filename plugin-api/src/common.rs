//! Types shared by every plugin interface: errors, knobs, properties, counters.

use abi_stable::{
    std_types::{RString, RVec},
    StableAbi,
};
use serde::{Deserialize, Serialize};

/// Who is at fault when a plugin call fails.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ErrorKind(pub u8);

impl ErrorKind {
    /// The input uses something the plugin does not implement.
    pub const UNSUPPORTED: ErrorKind = ErrorKind(0);
    /// The input (scene, knob value) is invalid.
    pub const INVALID_INPUT: ErrorKind = ErrorKind(1);
    /// The device or driver failed (no adapter, device lost, out of device memory).
    pub const DEVICE: ErrorKind = ErrorKind(2);
    /// A bug in the plugin.
    pub const INTERNAL: ErrorKind = ErrorKind(3);
    /// The plugin panicked; the panic was caught at the ABI boundary.
    pub const PANIC: ErrorKind = ErrorKind(4);
}

/// An error returned across the ABI.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PluginError {
    /// Who is at fault.
    pub kind: ErrorKind,
    /// One line, lowercase, no trailing period.
    pub message: RString,
}

impl PluginError {
    /// An error of `kind` with `message`.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> PluginError {
        PluginError {
            kind,
            message: RString::from(message.into()),
        }
    }

    /// The input needs `what`, which the plugin lacks: the message reads `needs <what>`, and
    /// the row's status `unsupported: needs <what>`. (A message built with [`PluginError::new`]
    /// and [`ErrorKind::UNSUPPORTED`] is shown as written, after `unsupported: `.)
    pub fn unsupported(what: impl Into<String>) -> PluginError {
        PluginError::new(ErrorKind::UNSUPPORTED, format!("needs {}", what.into()))
    }

    /// The input is invalid.
    pub fn invalid_input(message: impl Into<String>) -> PluginError {
        PluginError::new(ErrorKind::INVALID_INPUT, message)
    }

    /// The device failed.
    pub fn device(message: impl Into<String>) -> PluginError {
        PluginError::new(ErrorKind::DEVICE, message)
    }

    /// A bug in the plugin.
    pub fn internal(message: impl Into<String>) -> PluginError {
        PluginError::new(ErrorKind::INTERNAL, message)
    }
}

impl std::fmt::Display for PluginError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for PluginError {}

/// A named string: adapter details, init options, free-form metadata.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Property {
    /// Key, lowercase with underscores (`adapter`, `backend`, `driver`).
    pub key: RString,
    /// Value.
    pub value: RString,
}

impl Property {
    /// A property from any two strings.
    pub fn new(key: impl Into<String>, value: impl Into<String>) -> Property {
        Property {
            key: RString::from(key.into()),
            value: RString::from(value.into()),
        }
    }
}

/// A named numeric counter reported by a plugin (`triangles`, `bytes_uploaded`).
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Counter {
    /// Counter name, lowercase with underscores.
    pub name: RString,
    /// Value; must be finite.
    pub value: f64,
}

impl Counter {
    /// A counter.
    pub fn new(name: impl Into<String>, value: f64) -> Counter {
        Counter {
            name: RString::from(name.into()),
            value,
        }
    }
}

/// The type and range of one quality knob.
#[repr(u8)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum KnobKind {
    /// On or off.
    Bool {
        /// The default.
        default: bool,
    },
    /// An integer from a list of choices (e.g. MSAA sample counts).
    Int {
        /// The allowed values, ascending.
        choices: RVec<i64>,
        /// The default, one of `choices`.
        default: i64,
    },
    /// A real number in a range.
    Float {
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
        /// The default.
        default: f64,
        /// Whether sweeps should step logarithmically.
        log_scale: bool,
    },
    /// One of several named choices.
    Choice {
        /// The allowed names.
        choices: RVec<RString>,
        /// Index of the default in `choices`.
        default: u32,
    },
}

/// A knob a plugin offers: something that trades speed for accuracy.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnobSpec {
    /// Name, lowercase with underscores (`tolerance`, `msaa`, `anti_alias`).
    pub name: RString,
    /// One line saying what it does.
    pub doc: RString,
    /// Type, range and default.
    pub kind: KnobKind,
}

/// The value of one knob.
#[repr(u8)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum KnobValue {
    /// For [`KnobKind::Bool`].
    Bool(bool),
    /// For [`KnobKind::Int`].
    Int(i64),
    /// For [`KnobKind::Float`].
    Float(f64),
    /// For [`KnobKind::Choice`].
    Text(RString),
}

impl std::fmt::Display for KnobValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            KnobValue::Bool(v) => write!(f, "{}", if *v { "on" } else { "off" }),
            KnobValue::Int(v) => write!(f, "{v}"),
            KnobValue::Float(v) => write!(f, "{v}"),
            KnobValue::Text(v) => write!(f, "{v}"),
        }
    }
}

impl KnobKind {
    /// The default value.
    pub fn default_value(&self) -> KnobValue {
        match self {
            KnobKind::Bool { default } => KnobValue::Bool(*default),
            KnobKind::Int { default, .. } => KnobValue::Int(*default),
            KnobKind::Float { default, .. } => KnobValue::Float(*default),
            KnobKind::Choice { choices, default } => {
                KnobValue::Text(choices.get(*default as usize).cloned().unwrap_or_default())
            }
        }
    }

    /// Parses a value typed by a user (`on`, `4`, `0.01`, `fast`) and checks its range.
    pub fn parse(&self, text: &str) -> Result<KnobValue, String> {
        match self {
            KnobKind::Bool { .. } => match text {
                "on" | "true" | "1" | "yes" => Ok(KnobValue::Bool(true)),
                "off" | "false" | "0" | "no" => Ok(KnobValue::Bool(false)),
                _ => Err(format!("`{text}` is not on/off")),
            },
            KnobKind::Int { choices, .. } => {
                let v: i64 = text
                    .parse()
                    .map_err(|_| format!("`{text}` is not an integer"))?;
                if choices.is_empty() || choices.contains(&v) {
                    Ok(KnobValue::Int(v))
                } else {
                    let list: Vec<String> = choices.iter().map(|c| c.to_string()).collect();
                    Err(format!("{v} is not one of {}", list.join(", ")))
                }
            }
            KnobKind::Float { min, max, .. } => {
                let v: f64 = text
                    .parse()
                    .map_err(|_| format!("`{text}` is not a number"))?;
                if v.is_finite() && v >= *min && v <= *max {
                    Ok(KnobValue::Float(v))
                } else {
                    Err(format!("{v} is outside {min} ..= {max}"))
                }
            }
            KnobKind::Choice { choices, .. } => {
                if choices.iter().any(|c| c.as_str() == text) {
                    Ok(KnobValue::Text(RString::from(text)))
                } else {
                    let list: Vec<&str> = choices.iter().map(|c| c.as_str()).collect();
                    Err(format!("`{text}` is not one of {}", list.join(", ")))
                }
            }
        }
    }
}

/// A knob set to a value, as passed to `prepare`.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnobSetting {
    /// The knob's name.
    pub name: RString,
    /// Its value.
    pub value: KnobValue,
}

impl KnobSetting {
    /// A setting.
    pub fn new(name: impl Into<String>, value: KnobValue) -> KnobSetting {
        KnobSetting {
            name: RString::from(name.into()),
            value,
        }
    }
}

/// Looks a knob up in a list of settings.
pub fn knob<'a>(settings: &'a [KnobSetting], name: &str) -> Option<&'a KnobValue> {
    settings
        .iter()
        .find(|s| s.name.as_str() == name)
        .map(|s| &s.value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knob_parsing_checks_ranges() {
        let msaa = KnobKind::Int {
            choices: vec![1, 4].into(),
            default: 4,
        };
        assert_eq!(msaa.parse("4"), Ok(KnobValue::Int(4)));
        assert_eq!(msaa.parse("8"), Err("8 is not one of 1, 4".to_string()));
        let tol = KnobKind::Float {
            min: 1e-4,
            max: 10.0,
            default: 0.1,
            log_scale: true,
        };
        assert!(tol.parse("0.01").is_ok());
        assert!(tol.parse("100").is_err());
        assert!(tol.parse("NaN").is_err());
        let aa = KnobKind::Bool { default: true };
        assert_eq!(aa.parse("off"), Ok(KnobValue::Bool(false)));
    }
}
