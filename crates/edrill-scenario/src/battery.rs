//! The `[battery]` section: the pack, the sizes to compare, the floating charges, the site's
//! charger, and the mean load and shift used when there is no simulated job.
//!
//! ```toml
//! [battery]
//! pack = "200 kWh"                  # the rig's pack (nominal energy)
//! sizes = ["50 kWh", "100 kWh", "150 kWh", "200 kWh"]   # rows of the autonomy tables
//! depth_of_discharge = 0.9          # (0, 1]
//! state_of_health = 1.0             # (0, 1], present capacity / nominal
//! charge_efficiency = 0.95          # (0, 1]
//! discharge_efficiency = 0.95       # (0, 1]
//! max_discharge_c_rate = 1.0        # C; `inf` for no limit
//! max_charge_c_rate = 0.5
//! floating_charges = ["0 kW", "3.5 kW", "10 kW"]       # columns of the autonomy tables
//! charger = "3.5 kW"                # floating charge on this site, for the smallest pack
//! mean_load = "25 kW"               # tables when there is no simulated job
//! shift = "8 h"                     # working day the smallest pack must carry at the mean load
//! ```
//! Every key is optional. The defaults are the paper's (section 4.3): the modular sizes, the
//! three floating charges, the whole nominal energy usable without losses or power limits (the
//! assumptions behind Tables IV and V), no charger on site, 25 kW for 8 h.
//!
//! The pack as cells (an equivalent-circuit pack, [`edrill::battery::ecm`]) instead of `pack`:
//! ```toml
//! [battery]
//! cells = { chemistry = "LFP", capacity = "100 Ah", series = 200, parallel = 2 }
//! # optional in `cells`: series_resistance = "0.4 mOhm",
//! #   rc = [{ resistance = "0.6 mOhm", capacitance = "50 kF" }]  (one or two pairs),
//! #   min_voltage = "2.5 V", max_voltage = "3.65 V", max_discharge_c_rate = 1.0,
//! #   max_charge_c_rate = 0.5
//! thermal = { ambient = "25 degC", cooling = "1.5 W/K", heat_capacity = "2200 J/K",
//!             initial = "25 degC", derate_temperature = "45 degC", max_temperature = "60 degC",
//!             min_charge_temperature = "0 degC",   # no charge taken below it
//!             resistance_activation_energy = "20 kJ/mol" }   # R(T) by Arrhenius; "0 kJ/mol": none
//! limits = "end"                    # or "derate": what a limit does to the job
//! ```
//! The defaults of `cells` and `thermal` are [`edrill::battery::ecm::Cell::typical`] (PyBaMM's
//! ECM example scaled to the capacity) and [`edrill::battery::ecm::Thermal::typical`] (a
//! passively cooled LFP pack, scaled to the capacity);
//! `depth_of_discharge` and `state_of_health` apply to the cells too, and the pack energy of the
//! tables becomes the cells' nominal energy. Electrical quantities are read by `edrill::units`: `Ah`/`mAh`, `V`/`mV`,
//! `Ohm`/`mOhm` (`Ω`, `mΩ`), `F`/`kF`, `J/K`, `W/K`, and temperatures `K`, `degC` or `°C`.

use crate::error::{ScenarioError, Source};
use crate::raw::*;
use crate::text::{Q, Sign, quantity_value};
use edrill::battery::ecm::{Cell, Chemistry, EcmPack, LimitPolicy, RcPair, ZERO_CELSIUS};
use edrill::battery::{Charger, FLOATING_CHARGES, KWH, MODULAR_PACK_ENERGIES, Pack};
use edrill::units::Dimension as D;
use toml::Spanned;

/// The validated `[battery]` section, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct BatterySpec {
    /// The rig's pack; its DoD, SOH, efficiencies and C-rates apply to every size compared.
    pub pack: Pack,
    /// Nominal energies of the table rows and the smallest-pack search, J.
    pub sizes: Vec<f64>,
    /// Floating-charge columns, W.
    pub floating_charges: Vec<f64>,
    /// The floating charge available on this site.
    pub charger: Charger,
    /// Mean load when there is no simulated job, W.
    pub mean_load: f64,
    /// Working day the smallest pack must carry at the mean load, s.
    pub shift: f64,
    /// The pack as cells (equivalent circuit), when `cells` is given.
    pub cells: Option<EcmPack>,
}

impl Default for BatterySpec {
    fn default() -> Self {
        Self {
            pack: Pack::lossless(200.0 * KWH),
            sizes: MODULAR_PACK_ENERGIES.to_vec(),
            floating_charges: FLOATING_CHARGES.to_vec(),
            charger: Charger::NONE,
            mean_load: 25e3,
            shift: 8.0 * 3600.0,
            cells: None,
        }
    }
}

type R<T> = Result<T, ScenarioError>;

fn c_rate(src: &Source, n: &Option<Spanned<f64>>, field: &str, default: f64) -> R<f64> {
    let Some(n) = n else { return Ok(default) };
    let v = *n.get_ref();
    if v > 0.0 {
        Ok(v)
    } else {
        Err(src.error(
            n.span(),
            field,
            format!("{v} must be a positive C-rate (inf for no limit)"),
        ))
    }
}

fn list(
    src: &Source,
    raw: &Option<Spanned<Vec<Q>>>,
    field: &str,
    dimension: D,
    example: &str,
    sign: Sign,
    default: &[f64],
) -> R<Vec<f64>> {
    let Some(raw) = raw else {
        return Ok(default.to_vec());
    };
    if raw.get_ref().is_empty() {
        return Err(src.error(raw.span(), field, "give at least one value"));
    }
    raw.get_ref()
        .iter()
        .enumerate()
        .map(|(i, q)| src.quantity(q, &format!("{field}[{i}]"), dimension, example, sign))
        .collect()
}

/// Validates `[battery]`; defaults when the section is absent.
pub(crate) fn resolve(src: &Source, raw: Option<&Spanned<RawBattery>>) -> R<BatterySpec> {
    let default = BatterySpec::default();
    let Some(raw) = raw else { return Ok(default) };
    let b = raw.get_ref();
    let nominal = src.quantity_or(
        &b.pack,
        "battery.pack",
        D::ENERGY,
        "200 kWh",
        Sign::Positive,
        default.pack.nominal_energy,
    )?;
    let pack = Pack {
        nominal_energy: nominal,
        depth_of_discharge: src.fraction(
            &b.depth_of_discharge,
            "battery.depth_of_discharge",
            1.0,
        )?,
        state_of_health: src.fraction(&b.state_of_health, "battery.state_of_health", 1.0)?,
        charge_efficiency: src.fraction(&b.charge_efficiency, "battery.charge_efficiency", 1.0)?,
        discharge_efficiency: src.fraction(
            &b.discharge_efficiency,
            "battery.discharge_efficiency",
            1.0,
        )?,
        max_discharge_c_rate: c_rate(
            src,
            &b.max_discharge_c_rate,
            "battery.max_discharge_c_rate",
            f64::INFINITY,
        )?,
        max_charge_c_rate: c_rate(
            src,
            &b.max_charge_c_rate,
            "battery.max_charge_c_rate",
            f64::INFINITY,
        )?,
    };
    pack.validate()
        .map_err(|e| src.error(raw.span(), "battery", e.to_string()))?;
    let sizes = list(
        src,
        &b.sizes,
        "battery.sizes",
        D::ENERGY,
        "100 kWh",
        Sign::Positive,
        &default.sizes,
    )?;
    let floating_charges = list(
        src,
        &b.floating_charges,
        "battery.floating_charges",
        D::POWER,
        "3.5 kW",
        Sign::NonNegative,
        &default.floating_charges,
    )?;
    let charger = Charger {
        power: src.quantity_or(
            &b.charger,
            "battery.charger",
            D::POWER,
            "3.5 kW",
            Sign::NonNegative,
            0.0,
        )?,
    };
    let mean_load = src.quantity_or(
        &b.mean_load,
        "battery.mean_load",
        D::POWER,
        "25 kW",
        Sign::Positive,
        default.mean_load,
    )?;
    let shift = src.quantity_or(
        &b.shift,
        "battery.shift",
        D::TIME,
        "8 h",
        Sign::Positive,
        default.shift,
    )?;
    let cells = b
        .cells
        .as_ref()
        .map(|c| cells(src, b, c, &pack))
        .transpose()?;
    let mut pack = pack;
    if let Some(ecm) = &cells {
        if let Some(q) = &b.pack {
            return Err(src.error(
                q.span(),
                "battery.pack",
                "give either the pack's energy or its cells, not both",
            ));
        }
        pack.nominal_energy = ecm.nominal_energy();
    } else if let Some((span, field)) = b
        .thermal
        .as_ref()
        .map(|t| (t.span(), "battery.thermal"))
        .or(b.limits.as_ref().map(|l| (l.span(), "battery.limits")))
    {
        return Err(src.error(span, field, "needs the pack given as `cells`"));
    }
    Ok(BatterySpec {
        pack,
        sizes,
        floating_charges,
        charger,
        mean_load,
        shift,
        cells,
    })
}

/// A temperature in K, °C or degC, as an absolute temperature (K > 0).
pub(crate) fn temperature(src: &Source, q: &Option<Q>, field: &str, default: f64) -> R<f64> {
    let Some(q) = q else { return Ok(default) };
    let text = q.get_ref().0.trim();
    let parsed = [("K", 0.0), ("degC", ZERO_CELSIUS), ("°C", ZERO_CELSIUS)]
        .iter()
        .find_map(|(unit, offset)| {
            let number: f64 = text.strip_suffix(unit)?.trim().parse().ok()?;
            Some(number + offset)
        });
    match parsed {
        Some(v) if v > 0.0 && v.is_finite() => Ok(v),
        Some(_) => Err(src.error(q.span(), field, format!("{text:?} is below absolute zero"))),
        None => Err(src.error(
            q.span(),
            field,
            format!("{text:?} is not a temperature in K, degC or °C, e.g. \"25 degC\""),
        )),
    }
}

fn count(src: &Source, n: &Spanned<i64>, field: &str) -> R<usize> {
    let v = *n.get_ref();
    if (1..=100_000).contains(&v) {
        Ok(v as usize)
    } else {
        Err(src.error(
            n.span(),
            field,
            format!("{v} must be a whole number of cells from 1 to 100000"),
        ))
    }
}

/// The `cells`, `thermal` and `limits` keys into an equivalent-circuit pack.
fn cells(src: &Source, b: &RawBattery, raw: &Spanned<RawCells>, pack: &Pack) -> R<EcmPack> {
    let c = raw.get_ref();
    let chemistry = Chemistry::parse(c.chemistry.get_ref()).ok_or_else(|| {
        src.error(
            c.chemistry.span(),
            "battery.cells.chemistry",
            format!("{:?} is not one of \"LFP\", \"NMC\"", c.chemistry.get_ref()),
        )
    })?;
    let capacity = src.quantity(
        &c.capacity,
        "battery.cells.capacity",
        D::CHARGE,
        "100 Ah",
        Sign::Positive,
    )?;
    let mut cell = Cell::typical(chemistry, capacity)
        .map_err(|e| src.error(raw.span(), "battery.cells", e.to_string()))?;
    if let Some(q) = &c.series_resistance {
        cell.series_resistance = src.quantity(
            q,
            "battery.cells.series_resistance",
            D::RESISTANCE,
            "0.4 mOhm",
            Sign::Positive,
        )?;
    }
    if let Some(rc) = &c.rc {
        if rc.get_ref().len() > 2 {
            return Err(src.error(rc.span(), "battery.cells.rc", "give one or two RC pairs"));
        }
        cell.rc_pairs = rc
            .get_ref()
            .iter()
            .enumerate()
            .map(|(i, pair)| {
                let p = pair.get_ref();
                let field = |k: &str| format!("battery.cells.rc[{i}].{k}");
                Ok(RcPair {
                    resistance: src.quantity(
                        &p.resistance,
                        &field("resistance"),
                        D::RESISTANCE,
                        "0.6 mOhm",
                        Sign::Positive,
                    )?,
                    capacitance: src.quantity(
                        &p.capacitance,
                        &field("capacitance"),
                        D::CAPACITANCE,
                        "50 kF",
                        Sign::Positive,
                    )?,
                })
            })
            .collect::<R<Vec<_>>>()?;
    }
    if let Some(q) = &c.min_voltage {
        cell.min_voltage = src.quantity(
            q,
            "battery.cells.min_voltage",
            D::VOLTAGE,
            "2.5 V",
            Sign::Positive,
        )?;
    }
    if let Some(q) = &c.max_voltage {
        cell.max_voltage = src.quantity(
            q,
            "battery.cells.max_voltage",
            D::VOLTAGE,
            "3.65 V",
            Sign::Positive,
        )?;
        if cell.max_voltage <= cell.min_voltage {
            return Err(src.error(
                q.span(),
                "battery.cells.max_voltage",
                format!("must exceed the minimum voltage {} V", cell.min_voltage),
            ));
        }
    }
    cell.max_discharge_c_rate = c_rate(
        src,
        &c.max_discharge_c_rate,
        "battery.cells.max_discharge_c_rate",
        cell.max_discharge_c_rate,
    )?;
    cell.max_charge_c_rate = c_rate(
        src,
        &c.max_charge_c_rate,
        "battery.cells.max_charge_c_rate",
        cell.max_charge_c_rate,
    )?;
    let mut ecm = EcmPack::typical(chemistry, capacity, 1, 1)
        .map_err(|e| src.error(raw.span(), "battery.cells", e.to_string()))?;
    ecm.cell = cell;
    ecm.series = count(src, &c.series, "battery.cells.series")?;
    ecm.parallel = count(src, &c.parallel, "battery.cells.parallel")?;
    ecm.depth_of_discharge = pack.depth_of_discharge;
    ecm.state_of_health = pack.state_of_health;
    if let Some(t) = &b.thermal {
        let t = t.get_ref();
        let th = &mut ecm.thermal;
        if let Some(q) = &t.heat_capacity {
            th.heat_capacity = src.quantity(
                q,
                "battery.thermal.heat_capacity",
                D::HEAT_CAPACITY,
                "1000 J/K",
                Sign::Positive,
            )?;
        }
        if let Some(q) = &t.cooling {
            th.cooling = src.quantity(
                q,
                "battery.thermal.cooling",
                D::THERMAL_CONDUCTANCE,
                "10 W/K",
                Sign::NonNegative,
            )?;
        }
        if let Some(q) = &t.resistance_activation_energy {
            let field = "battery.thermal.resistance_activation_energy";
            let text = q.get_ref().0.trim();
            let per_mole = |e: String| {
                src.error(
                    q.span(),
                    field,
                    format!(
                        "{e}: expected an energy per mole, e.g. \"20 kJ/mol\" (\"0 kJ/mol\": \
                         resistances that do not depend on the temperature)"
                    ),
                )
            };
            let energy = (text.strip_suffix("/mol"))
                .ok_or_else(|| per_mole(format!("{text:?} is not per mole")))?;
            th.resistance_activation_energy =
                quantity_value(energy, D::ENERGY, "20 kJ", Sign::NonNegative).map_err(per_mole)?;
        }
        th.ambient = temperature(src, &t.ambient, "battery.thermal.ambient", th.ambient)?;
        th.initial = temperature(src, &t.initial, "battery.thermal.initial", th.ambient)?;
        th.derate_temperature = temperature(
            src,
            &t.derate_temperature,
            "battery.thermal.derate_temperature",
            th.derate_temperature,
        )?;
        th.max_temperature = temperature(
            src,
            &t.max_temperature,
            "battery.thermal.max_temperature",
            th.max_temperature,
        )?;
        th.min_charge_temperature = temperature(
            src,
            &t.min_charge_temperature,
            "battery.thermal.min_charge_temperature",
            th.min_charge_temperature,
        )?;
        if th.min_charge_temperature >= th.derate_temperature {
            let span = (t.min_charge_temperature.as_ref()).map_or(raw.span(), |q| q.span());
            return Err(src.error(
                span,
                "battery.thermal.min_charge_temperature",
                "must be below the derating temperature",
            ));
        }
        if th.max_temperature <= th.derate_temperature {
            let span = t.max_temperature.as_ref().map_or(raw.span(), |q| q.span());
            return Err(src.error(
                span,
                "battery.thermal.max_temperature",
                "must exceed the derating temperature",
            ));
        }
        if th.initial >= th.max_temperature {
            let span = t.initial.as_ref().map_or(raw.span(), |q| q.span());
            return Err(src.error(
                span,
                "battery.thermal.initial",
                "must be below the maximum temperature",
            ));
        }
    }
    if let Some(l) = &b.limits {
        ecm.policy = match src.choice(l, "battery.limits", &["end", "derate"])? {
            "end" => LimitPolicy::End,
            _ => LimitPolicy::Derate,
        };
    }
    ecm.validate()
        .map_err(|e| src.error(raw.span(), "battery.cells", e.to_string()))?;
    Ok(ecm)
}

#[cfg(test)]
mod tests {
    use crate::{ScenarioError, parse_str};

    /// A scenario without a [battery] section.
    const REFERENCE: &str = include_str!("../../../scenarios/pilot.toml");

    fn with_battery(section: &str) -> String {
        format!("{REFERENCE}\n[battery]\n{section}\n")
    }

    fn refuse(section: &str) -> (ScenarioError, usize) {
        let text = with_battery(section);
        let line = text.lines().count();
        let e = parse_str("job.toml", &text, None).expect_err("must be refused");
        (e, line)
    }

    #[test]
    fn absent_section_gives_the_papers_assumptions() {
        let s = parse_str("pilot", REFERENCE, None).unwrap();
        assert_eq!(s.battery, super::BatterySpec::default());
        assert_eq!(s.battery.pack.depth_of_discharge, 1.0);
        assert_eq!(s.battery.sizes.len(), 4);
    }

    #[test]
    fn a_full_section_converts_to_si() {
        let text = with_battery(
            "pack = \"150 kWh\"\nsizes = [\"60 kWh\", \"120 kWh\"]\ndepth_of_discharge = 0.9\n\
             state_of_health = 0.85\ncharge_efficiency = 0.95\ndischarge_efficiency = 0.96\n\
             max_discharge_c_rate = 1.0\nmax_charge_c_rate = inf\n\
             floating_charges = [\"0 kW\", \"3 kW\"]\ncharger = \"3 kW\"\n\
             mean_load = \"20 kW\"\nshift = \"10 h\"",
        );
        let b = parse_str("job.toml", &text, None).unwrap().battery;
        assert_eq!(b.pack.nominal_energy, 150.0 * 3.6e6);
        assert_eq!(b.sizes, vec![60.0 * 3.6e6, 120.0 * 3.6e6]);
        assert_eq!(b.pack.depth_of_discharge, 0.9);
        assert_eq!(b.pack.state_of_health, 0.85);
        assert_eq!(b.pack.discharge_efficiency, 0.96);
        assert_eq!(b.pack.max_charge_c_rate, f64::INFINITY);
        assert_eq!(b.floating_charges, vec![0.0, 3000.0]);
        assert_eq!(b.charger.power, 3000.0);
        assert_eq!(b.mean_load, 20e3);
        assert_eq!(b.shift, 36000.0);
    }

    #[test]
    fn depth_of_discharge_outside_the_unit_interval_is_refused_where_written() {
        let (e, line) = refuse("depth_of_discharge = 1.5");
        assert_eq!(
            e.to_string(),
            format!(
                "job.toml:{line}:22: field `battery.depth_of_discharge`: 1.5 must lie in (0, 1]"
            )
        );
        let (e, _) = refuse("depth_of_discharge = 0.0");
        assert_eq!(e.field, "battery.depth_of_discharge");
    }

    #[test]
    fn negative_capacity_and_wrong_units_are_refused() {
        let (e, line) = refuse("pack = \"-50 kWh\"");
        assert_eq!(
            e.to_string(),
            format!("job.toml:{line}:8: field `battery.pack`: \"-50 kWh\" must be positive")
        );
        let (e, _) = refuse("sizes = [\"50 kWh\", \"100 kW\"]");
        assert_eq!(e.field, "battery.sizes[1]");
        assert!(e.message.contains("is a power, expected"), "{e}");
        let (e, _) = refuse("floating_charges = []");
        assert_eq!(e.field, "battery.floating_charges");
        let (e, _) = refuse("max_discharge_c_rate = -1.0");
        assert!(e.message.contains("positive C-rate"), "{e}");
        let (e, _) = refuse("voltage = \"400 V\"");
        assert_eq!(e.field, "battery.voltage");
    }

    const CELLS: &str = "cells = { chemistry = \"LFP\", capacity = \"100 Ah\", series = 200, \
                         parallel = 2 }";

    #[test]
    fn cells_make_an_equivalent_circuit_pack() {
        let text = with_battery(&format!(
            "{CELLS}\nthermal = {{ ambient = \"35 degC\", cooling = \"2 W/K\", \
             max_temperature = \"328.15 K\" }}\nlimits = \"derate\"\ndepth_of_discharge = 0.8"
        ));
        let b = parse_str("job.toml", &text, None).unwrap().battery;
        let ecm = b.cells.expect("cells");
        assert_eq!((ecm.series, ecm.parallel), (200, 2));
        assert_eq!(ecm.cell.capacity, 100.0 * 3600.0);
        assert!((ecm.thermal.ambient - 308.15).abs() < 1e-9);
        assert!((ecm.thermal.initial - 308.15).abs() < 1e-9);
        assert_eq!(ecm.thermal.cooling, 2.0);
        assert!((ecm.thermal.max_temperature - 328.15).abs() < 1e-9);
        assert_eq!(ecm.policy, edrill::battery::ecm::LimitPolicy::Derate);
        assert_eq!(ecm.depth_of_discharge, 0.8);
        // The tables' pack energy is the cells' nominal energy.
        assert_eq!(b.pack.nominal_energy, ecm.nominal_energy());
        let text = with_battery(
            "cells = { chemistry = \"nmc\", capacity = \"50000 mAh\", series = 100, \
             parallel = 1, series_resistance = \"1.5 mOhm\", min_voltage = \"3.0 V\", \
             rc = [{ resistance = \"1 mOhm\", capacitance = \"30 kF\" }, \
             { resistance = \"0.5mΩ\", capacitance = \"1000000 F\" }] }",
        );
        let ecm = parse_str("job.toml", &text, None)
            .unwrap()
            .battery
            .cells
            .unwrap();
        assert_eq!(ecm.cell.capacity, 50.0 * 3600.0);
        assert!((ecm.cell.series_resistance - 1.5e-3).abs() < 1e-15);
        assert_eq!(ecm.cell.rc_pairs.len(), 2);
        assert!((ecm.cell.rc_pairs[1].resistance - 0.5e-3).abs() < 1e-15);
        assert_eq!(ecm.cell.rc_pairs[0].capacitance, 30e3);
        assert_eq!(ecm.cell.min_voltage, 3.0);
    }

    #[test]
    fn bad_cells_are_refused_where_written() {
        let cases: &[(&str, &str, &str)] = &[
            (
                "cells = { chemistry = \"LCO\", capacity = \"100 Ah\", series = 1, parallel = 1 }",
                "battery.cells.chemistry",
                "is not one of",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"100 kWh\", series = 1, parallel = 1 }",
                "battery.cells.capacity",
                "expected a charge",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"-5 Ah\", series = 1, parallel = 1 }",
                "battery.cells.capacity",
                "must be positive",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 0, parallel = 1 }",
                "battery.cells.series",
                "whole number of cells",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 1, parallel = -2 }",
                "battery.cells.parallel",
                "whole number of cells",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 1, parallel = 1, \
                 max_voltage = \"2 V\" }",
                "battery.cells.max_voltage",
                "must exceed the minimum",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 1, parallel = 1, \
                 series_resistance = \"3 V\" }",
                "battery.cells.series_resistance",
                "is a voltage, expected a resistance",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 1, parallel = 1, \
                 rc = [{ resistance = \"1 mOhm\", capacitance = \"0 F\" }] }",
                "battery.cells.rc[0].capacitance",
                "must be positive",
            ),
            (
                "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 1, parallel = 1, \
                 max_charge_c_rate = 0.0 }",
                "battery.cells.max_charge_c_rate",
                "positive C-rate",
            ),
        ];
        for (section, field, message) in cases {
            let (e, line) = refuse(section);
            assert_eq!(e.field, *field, "{e}");
            assert!(e.message.contains(message), "{e}");
            assert_eq!(e.line, line, "{e}");
            assert!(e.column > 1, "{e}");
        }
        let (e, _) = refuse(
            "cells = { chemistry = \"LFP\", capacity = \"5 Ah\", series = 1, parallel = 1, \
             colour = \"red\" }",
        );
        assert!(
            e.field.ends_with("colour") && e.message.contains("unknown key"),
            "{e}"
        );
        let with = |extra: &str| format!("{CELLS}\n{extra}");
        let (e, _) = refuse(&with("thermal = { ambient = \"-300 degC\" }"));
        assert_eq!(e.field, "battery.thermal.ambient");
        assert!(e.message.contains("below absolute zero"), "{e}");
        let (e, _) = refuse(&with("thermal = { min_charge_temperature = \"50 degC\" }"));
        assert_eq!(e.field, "battery.thermal.min_charge_temperature");
        assert!(e.message.contains("below the derating"), "{e}");
        let (e, _) = refuse(&with("thermal = { ambient = \"25 F\" }"));
        assert!(e.message.contains("not a temperature"), "{e}");
        for bad in ["20 kJ", "-5 kJ/mol", "20 kW/mol", "x/mol"] {
            let (e, _) = refuse(&with(&format!(
                "thermal = {{ resistance_activation_energy = \"{bad}\" }}"
            )));
            assert_eq!(
                e.field, "battery.thermal.resistance_activation_energy",
                "{bad}"
            );
            assert!(e.message.contains("e.g. \"20 kJ/mol\""), "{bad}: {e}");
        }
        for (text, joules) in [("30 kJ/mol", 30e3), ("0 J/mol", 0.0), ("25000 J/mol", 25e3)] {
            let text = with_battery(&with(&format!(
                "thermal = {{ resistance_activation_energy = \"{text}\" }}"
            )));
            let b = parse_str("job.toml", &text, None).unwrap().battery;
            assert_eq!(
                b.cells.unwrap().thermal.resistance_activation_energy,
                joules
            );
        }
        let (e, _) = refuse(&with(
            "thermal = { derate_temperature = \"60 degC\", max_temperature = \"50 degC\" }",
        ));
        assert_eq!(e.field, "battery.thermal.max_temperature");
        let (e, _) = refuse(&with("thermal = { initial = \"70 degC\" }"));
        assert_eq!(e.field, "battery.thermal.initial");
        let (e, _) = refuse(&with("limits = \"ignore\""));
        assert_eq!(e.field, "battery.limits");
        let (e, _) = refuse(&with("pack = \"200 kWh\""));
        assert_eq!(e.field, "battery.pack");
        assert!(e.message.contains("not both"), "{e}");
        let (e, _) = refuse("limits = \"derate\"");
        assert!(e.message.contains("needs the pack given as `cells`"), "{e}");
    }
}
