//! The names a scenario's fields take from a list (presets, materials, manoeuvres), for a
//! face's pickers: each field's dotted path and its names, as the scenario accepts them.

use edrill::soils::SoilLibrary;
use edrill::tracks::soil::TerrainSoil;
use serde::Serialize;

/// One field's names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Choices {
    /// The field's dotted path (`soil.preset`).
    pub field: &'static str,
    /// The names it takes.
    pub names: Vec<String>,
}

/// Every field that takes a name from a list, with its names.
pub fn catalogue() -> Vec<Choices> {
    let owned = |names: &[&str]| names.iter().map(|n| n.to_string()).collect();
    vec![
        Choices {
            field: "rig.preset",
            names: owned(&["reference"]),
        },
        Choices {
            field: "soil.preset",
            names: SoilLibrary::reference().names().map(String::from).collect(),
        },
        Choices {
            field: "crossing.pipe.material",
            names: owned(&["pe4710", "pe100", "pe3608", "steel"]),
        },
        Choices {
            field: "tracks.soil.preset",
            names: owned(&TerrainSoil::PRESET_NAMES),
        },
        Choices {
            field: "tracks.manoeuvre",
            names: owned(&crate::tracks::MANOEUVRES),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{example, parse_str, sweep::set_value};

    /// Every name of the catalogue, put into the crossing example (steel with its wall and
    /// grade), makes a valid scenario; a name off the list is refused at that field.
    #[test]
    fn every_name_is_accepted_and_others_refused_at_their_field() {
        let base = example("crossing").unwrap().text;
        for choices in catalogue() {
            assert!(!choices.names.is_empty(), "{}", choices.field);
            for name in &choices.names {
                let mut text =
                    set_value("t", base, choices.field, toml::Value::String(name.clone())).unwrap();
                if name == "steel" {
                    text = set_value("t", &text, "crossing.pipe.wall", "7.11 mm".into()).unwrap();
                    text = set_value("t", &text, "crossing.pipe.grade", "X52".into()).unwrap();
                    text = text.replace("dr = 11\n", "");
                }
                parse_str("t", &text, None)
                    .unwrap_or_else(|e| panic!("{} = {name:?}: {e}", choices.field));
            }
            let text = set_value("t", base, choices.field, "no-such-name".into()).unwrap();
            let e = parse_str("t", &text, None).unwrap_err();
            assert!(
                e.field
                    .starts_with(choices.field.split('.').next().unwrap()),
                "{e}"
            );
        }
    }
}
