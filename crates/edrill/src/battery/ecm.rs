//! Equivalent-circuit (Thevenin) pack: cells in series and parallel, open-circuit voltage
//! against state of charge, a series resistance and one or two RC pairs, current, voltage and
//! temperature limits, and a lumped thermal model.
//!
//! # The circuit (per cell; REFERENCES.md "Thevenin pack", PyBaMM's
//! `pybamm.equivalent_circuit.Thevenin`)
//! `V = OCV(SOC) − I·R₀ − Σ V_k`, `dV_k/dt = I/C_k − V_k/(R_k C_k)`, `dSOC/dt = −I/Q`,
//! current `I` positive on discharge. A pack of `s` cells in series and `p` in parallel, all
//! alike (no imbalance), has `s·OCV`, `R₀·s/p`, and carries `p·I`; its terminal power is
//! `s·p·V·I`, so every quantity is computed per cell with the pack power divided by `s·p`.
//!
//! # Power to current
//! Over a sub-step `h` the cell current is held constant; given the initial state the exact
//! solution of the circuit is known (`SOC` linear, each `V_k` exponential), so the energy the
//! cell delivers over the sub-step is a closed-form function of `I`:
//! `W(I) = Q·(U(SOC₀) − U(SOC₁)) − I·Σ∫V_k dt − I²R₀h`, with `U(x) = ∫₀ˣ OCV` (exact for the
//! piecewise-linear table). The current is the root of `W(I) = P·h` (safeguarded Newton, started
//! from the quadratic `R₀I² − (OCV − ΣV_k)I + P = 0`), so the energy delivered over every
//! sub-step is the power asked for, to round-off. When the power cannot be delivered within the
//! limits the pack either ends the job or derates (delivers what the limits allow) and records
//! why ([`LimitPolicy`]).
//!
//! # Limits
//! Checked on the cell at the end of each sub-step: current (discharge and charge, C-rates),
//! terminal voltage (`min_voltage` on discharge, `max_voltage` on charge), state of charge (the
//! usable floor `1 − DoD` ends the job; full stops the charge), temperature (the allowed current
//! falls linearly from full at `derate_temperature` to zero at `max_temperature` when derating;
//! reaching `max_temperature` ends the job otherwise; below `min_charge_temperature`, 0 °C by
//! default, no charge is taken at all: lithium plates on a cold graphite anode, and cell
//! datasheets allow charging only from 0 °C, e.g. EVE's LF280N LFP cell, "charging working
//! temperature 0 °C ~ 60 °C", discharge from −30 °C). Charge that cannot be taken (full, cold,
//! or at a limit) is not stored: the charger throttles, regenerated power goes to the brake
//! resistor. The taper some datasheets give between 0 and 10 °C (0.1-0.2 C) is left out.
//!
//! # Heat
//! Lumped per cell: `C_th·dT/dt = q − G·(T − T_amb)` with `q = I²R₀ + Σ V_k²/R_k` the
//! irreversible heat (entropic heat left out), integrated exactly over each sub-step with `q` at
//! its sub-step mean.
//!
//! # Resistance and temperature
//! Every resistance (`R₀` and each `R_k`; the capacitances kept) follows Arrhenius:
//! `R(T) = R(25 °C)·exp(E_a/R_gas·(1/T − 1/298.15 K))`, at the cell's temperature at the start
//! of each sub-step. The default `E_a` = 20 kJ/mol is PyBaMM's `ECM_Example` DC resistance's
//! (a demonstration set): `R` doubles from 25 °C to about 0 °C and is 4.2 times at −20 °C. An
//! LFP cathode's charge-transfer resistance alone has 33.8-40.9 kJ/mol (Electrochimica Acta 60
//! (2012) 269-273); a cell's ohmic part, less.
//!
//! # OCV tables
//! Piecewise-linear breakpoints published by Sunil, Pattipati & Balasingam, "Piecewise Linear
//! Approximation of Battery Open-Circuit Voltage Characteristics Using Dynamic Programming",
//! IEEE Trans. Instrum. Meas. (2025), from pseudo-OCV tests of commercial cells (data and
//! breakpoints in github.com/soorajsunil/Piecewise-Battery-OCV): LFP — Lithium Werks
//! APR18650M1B (C/32 at room temperature); NMC — Samsung INR21700-40T (C/20). Ten breakpoints
//! each; the curve between them is the published piecewise-linear approximation.
//!
//! # Left out
//! Resistances that depend on SOC or current (constant here); the capacity's own fall in the
//! cold (a Victron LFP battery gives 80 % at 0 °C, 50 % at −20 °C); hysteresis; entropic
//! heat; cell-to-cell imbalance and the BMS's balancing; the converter between the pack and the
//! drives (its loss is in the job's drive losses); the SOC is the model's true state, not an
//! estimate. When the pack derates, the job is not told (the [`super::EnergySource`]
//! trait carries only the state of charge): the shortfall is reported by the pack.

use crate::Error;

/// One ampere-hour, C (A·s).
pub const AH: f64 = 3600.0;
pub use crate::units::ZERO_CELSIUS;

/// Cell chemistry: picks the open-circuit voltage table and the default voltage limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "UPPERCASE")]
pub enum Chemistry {
    /// Lithium iron phosphate / graphite.
    Lfp,
    /// Nickel manganese cobalt oxide / graphite.
    Nmc,
}

impl std::fmt::Display for Chemistry {
    /// As it is written: "LFP", "NMC".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Lfp => "LFP",
            Self::Nmc => "NMC",
        })
    }
}

/// LFP, Lithium Werks APR18650M1B, C/32 (Sunil et al. 2025): (SOC, OCV V).
pub const LFP_OCV: [(f64, f64); 10] = [
    (0.0000, 2.0102),
    (0.0033, 2.4177),
    (0.0117, 2.7405),
    (0.0267, 2.9299),
    (0.0534, 3.0872),
    (0.0885, 3.1942),
    (0.2972, 3.2772),
    (0.9833, 3.3511),
    (0.9950, 3.4180),
    (1.0000, 3.5981),
];

/// NMC, Samsung INR21700-40T, C/20 (Sunil et al. 2025): (SOC, OCV V).
pub const NMC_OCV: [(f64, f64); 10] = [
    (0.0000, 2.5000),
    (0.0050, 2.8080),
    (0.0352, 3.1179),
    (0.0854, 3.3182),
    (0.1357, 3.4193),
    (0.2915, 3.5826),
    (0.4523, 3.6941),
    (0.8392, 4.0664),
    (0.9548, 4.1121),
    (1.0000, 4.2000),
];

impl Chemistry {
    /// The published OCV breakpoints.
    pub fn ocv_points(self) -> &'static [(f64, f64)] {
        match self {
            Chemistry::Lfp => &LFP_OCV,
            Chemistry::Nmc => &NMC_OCV,
        }
    }

    /// Datasheet-typical cell voltage window (V): LFP 2.5-3.65 V, NMC 2.5-4.2 V.
    pub fn voltage_window(self) -> (f64, f64) {
        match self {
            Chemistry::Lfp => (2.5, 3.65),
            Chemistry::Nmc => (2.5, 4.2),
        }
    }

    /// Parses "LFP" or "NMC" (any case).
    pub fn parse(text: &str) -> Option<Self> {
        match text.to_ascii_uppercase().as_str() {
            "LFP" => Some(Chemistry::Lfp),
            "NMC" => Some(Chemistry::Nmc),
            _ => None,
        }
    }
}

/// A piecewise-linear open-circuit voltage against SOC, with its exact integral.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct OcvTable {
    /// Breakpoints (SOC 0-1 increasing, from 0 to 1; OCV V increasing).
    pub points: Vec<(f64, f64)>,
    /// `∫₀^soc_i OCV`, V (per unit SOC), at each breakpoint.
    cumulative: Vec<f64>,
}

impl OcvTable {
    /// A table from breakpoints: SOC from 0 to 1, both strictly increasing, OCV positive.
    pub fn new(points: &[(f64, f64)]) -> Result<Self, Error> {
        let bad = |reason: String| Error::Ecm {
            what: "OCV table",
            reason,
        };
        if points.len() < 2 {
            return Err(bad("needs at least two breakpoints".into()));
        }
        if points[0].0 != 0.0 || points[points.len() - 1].0 != 1.0 {
            return Err(bad("SOC must run from 0 to 1".into()));
        }
        for w in points.windows(2) {
            if !(w[1].0 > w[0].0) || !(w[1].1 > w[0].1) {
                return Err(bad(format!(
                    "SOC and OCV must both increase: ({}, {}) then ({}, {})",
                    w[0].0, w[0].1, w[1].0, w[1].1
                )));
            }
        }
        if !(points[0].1 > 0.0) || points.iter().any(|p| !p.1.is_finite()) {
            return Err(bad("voltages must be positive and finite".into()));
        }
        let mut cumulative = vec![0.0];
        for w in points.windows(2) {
            let last = cumulative[cumulative.len() - 1];
            cumulative.push(last + 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0));
        }
        Ok(Self {
            points: points.to_vec(),
            cumulative,
        })
    }

    fn segment(&self, soc: f64) -> usize {
        self.points
            .partition_point(|p| p.0 <= soc)
            .clamp(1, self.points.len() - 1)
            - 1
    }

    /// OCV at `soc` (V), linear between breakpoints and extended linearly beyond them.
    pub fn voltage(&self, soc: f64) -> f64 {
        let i = self.segment(soc);
        let (a, b) = (self.points[i], self.points[i + 1]);
        a.1 + (b.1 - a.1) * (soc - a.0) / (b.0 - a.0)
    }

    /// `U(soc) = ∫₀^soc OCV(x) dx`, V (exact for the piecewise-linear curve).
    pub fn integral(&self, soc: f64) -> f64 {
        let i = self.segment(soc);
        let a = self.points[i];
        self.cumulative[i] + 0.5 * (a.1 + self.voltage(soc)) * (soc - a.0)
    }
}

/// One RC pair of the Thevenin circuit (per cell).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RcPair {
    /// Ω
    pub resistance: f64,
    /// F
    pub capacitance: f64,
}

/// One cell (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Cell {
    /// Cell chemistry (LFP or NMC); sets the default OCV table and voltage window.
    pub chemistry: Chemistry,
    /// Open-circuit voltage against state of charge, piecewise linear, V.
    pub ocv: OcvTable,
    /// Nominal capacity, C (A·s; [`AH`] per ampere-hour).
    pub capacity: f64,
    /// Series resistance `R₀`, Ω.
    pub series_resistance: f64,
    /// One or two RC pairs (none is allowed: a pure-resistance cell).
    pub rc_pairs: Vec<RcPair>,
    /// Terminal-voltage limits, V.
    pub min_voltage: f64,
    /// Highest terminal voltage (the limit on charge), V.
    pub max_voltage: f64,
    /// Continuous current limits, C-rate (multiples of the capacity per hour).
    pub max_discharge_c_rate: f64,
    /// Continuous charge current limit, C-rate.
    pub max_charge_c_rate: f64,
}

impl Cell {
    /// A cell of `capacity` (C) with the resistances of PyBaMM's `ECM_Example` parameter set
    /// (100 Ah, DC resistance 1 mΩ at 25 °C and 50 % SOC, split 40 % into R₀ = 0.4 mΩ and 60 % into
    /// R₁ = 0.6 mΩ with τ₁ = 30 s) scaled as `1/capacity`, the chemistry's OCV table and voltage
    /// window, 1 C continuous discharge and 0.5 C charge (REFERENCES.md: LFP 0.25-1 C).
    pub fn typical(chemistry: Chemistry, capacity: f64) -> Result<Self, Error> {
        let scale = 100.0 * AH / capacity;
        let r1 = 0.6e-3 * scale;
        let (min_voltage, max_voltage) = chemistry.voltage_window();
        let cell = Self {
            chemistry,
            ocv: OcvTable::new(chemistry.ocv_points())?,
            capacity,
            series_resistance: 0.4e-3 * scale,
            rc_pairs: vec![RcPair {
                resistance: r1,
                capacitance: 30.0 / r1,
            }],
            min_voltage,
            max_voltage,
            max_discharge_c_rate: 1.0,
            max_charge_c_rate: 0.5,
        };
        cell.validate()?;
        Ok(cell)
    }

    /// Checks the cell: positive capacity, resistances, voltages and C-rates, at most two RC pairs, `max_voltage > min_voltage`.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = |what: &'static str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid(what, "be positive", value))
            }
        };
        positive("cell capacity (C)", self.capacity)?;
        positive("series resistance (Ω)", self.series_resistance)?;
        positive("minimum cell voltage (V)", self.min_voltage)?;
        positive("maximum cell voltage (V)", self.max_voltage)?;
        for (what, c) in [
            ("discharge C-rate", self.max_discharge_c_rate),
            ("charge C-rate", self.max_charge_c_rate),
        ] {
            if c.is_nan() || c <= 0.0 {
                return Err(Error::invalid(what, "be positive", c));
            }
        }
        if self.rc_pairs.len() > 2 {
            return Err(Error::Ecm {
                what: "RC pairs",
                reason: format!("at most two, got {}", self.rc_pairs.len()),
            });
        }
        for rc in &self.rc_pairs {
            positive("RC resistance (Ω)", rc.resistance)?;
            positive("RC capacitance (F)", rc.capacitance)?;
        }
        if !(self.max_voltage > self.min_voltage) {
            return Err(Error::Ecm {
                what: "voltage window",
                reason: format!(
                    "maximum {} V must exceed minimum {} V",
                    self.max_voltage, self.min_voltage
                ),
            });
        }
        Ok(())
    }
}

/// Lumped thermal model of one cell (SI, temperatures in K).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Thermal {
    /// Heat capacity of one cell `C_th`, J/K.
    pub heat_capacity: f64,
    /// Cooling coefficient `G` (h·A) from one cell to the ambient, W/K (0: adiabatic).
    pub cooling: f64,
    /// Ambient (and coolant) temperature, K.
    pub ambient: f64,
    /// Temperature at the start, K.
    pub initial: f64,
    /// Current derating starts here, K.
    pub derate_temperature: f64,
    /// The cell must not exceed this, K.
    pub max_temperature: f64,
    /// Below this the cell takes no charge, K.
    pub min_charge_temperature: f64,
    /// Activation energy of the resistances' Arrhenius law, J/mol (0: resistances that do not
    /// depend on the temperature): every resistance is its value at 25 °C times
    /// `exp(E_a/R_gas·(1/T − 1/298.15 K))` at the cell's temperature `T` (module doc).
    pub resistance_activation_energy: f64,
}

/// The molar gas constant, J/(mol·K).
pub const GAS_CONSTANT: f64 = 8.314_462_618;

/// The temperature the cell's resistances are given at, K (25 °C).
pub const RESISTANCE_REFERENCE_TEMPERATURE: f64 = ZERO_CELSIUS + 25.0;

/// The typical activation energy of a cell's resistances, J/mol: PyBaMM's `ECM_Example` DC
/// resistance (20 kJ/mol); an LFP cathode's charge-transfer resistance alone rises faster (33.8
/// kJ/mol on charge, 40.9 on discharge, Electrochimica Acta 60 (2012) 269-273), the ohmic
/// part slower.
pub const TYPICAL_ACTIVATION_ENERGY: f64 = 20e3;

impl Thermal {
    /// A cell in a passively cooled pack, scaled with the capacity (C): per 100 Ah a heat
    /// capacity of 2200 J/K (an LFP cell's 1130 J/(kg·K), Steinhardt et al., J. Power Sources
    /// 522 (2022) 230829 as batterydesign.net tabulates it, over about 1.95 kg: 320 Wh at
    /// 165 Wh/kg, an estimate) and 1.5 W/K to the ambient (a pack without a cold plate, 1-2 W/K:
    /// an estimate; PyBaMM's 10 W/K cell-to-jig coefficient is a cold plate's); 25 °C ambient and
    /// start, derating from 45 °C, limit 60 °C (a common LFP/NMC datasheet discharge limit), no
    /// charge below 0 °C, resistances by Arrhenius with [`TYPICAL_ACTIVATION_ENERGY`] (module
    /// doc).
    pub fn typical(capacity: f64) -> Self {
        let scale = capacity / (100.0 * AH);
        Self {
            heat_capacity: 2200.0 * scale,
            cooling: 1.5 * scale,
            ambient: ZERO_CELSIUS + 25.0,
            initial: ZERO_CELSIUS + 25.0,
            derate_temperature: ZERO_CELSIUS + 45.0,
            max_temperature: ZERO_CELSIUS + 60.0,
            min_charge_temperature: ZERO_CELSIUS,
            resistance_activation_energy: TYPICAL_ACTIVATION_ENERGY,
        }
    }

    /// The factor on every resistance at cell temperature `t` (K): 1 at 25 °C (the Arrhenius
    /// law of [`Thermal::resistance_activation_energy`]).
    pub fn resistance_factor(&self, t: f64) -> f64 {
        let a = self.resistance_activation_energy / GAS_CONSTANT;
        (a * (1.0 / t - 1.0 / RESISTANCE_REFERENCE_TEMPERATURE)).exp()
    }

    /// Checks the thermal inputs: positive heat capacity and temperatures, cooling ≥ 0, the maximum temperature above the derating one and above the initial one.
    pub fn validate(&self) -> Result<(), Error> {
        for (what, value) in [
            ("cell heat capacity (J/K)", self.heat_capacity),
            ("ambient temperature (K)", self.ambient),
            ("initial temperature (K)", self.initial),
            ("derating temperature (K)", self.derate_temperature),
            ("maximum temperature (K)", self.max_temperature),
            (
                "minimum charging temperature (K)",
                self.min_charge_temperature,
            ),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(Error::invalid(what, "be positive", value));
            }
        }
        if !(self.cooling >= 0.0 && self.cooling.is_finite()) {
            return Err(Error::invalid(
                "cooling coefficient (W/K)",
                "be zero or positive and finite",
                self.cooling,
            ));
        }
        let ea = self.resistance_activation_energy;
        if !(ea >= 0.0 && ea.is_finite()) {
            return Err(Error::invalid(
                "resistance activation energy (J/mol)",
                "be zero or positive and finite",
                ea,
            ));
        }
        if !(self.max_temperature > self.derate_temperature) {
            return Err(Error::Ecm {
                what: "temperature limits",
                reason: "the maximum must exceed the derating temperature".into(),
            });
        }
        if !(self.min_charge_temperature < self.derate_temperature) {
            return Err(Error::Ecm {
                what: "minimum charging temperature",
                reason: "must be below the derating temperature".into(),
            });
        }
        if self.initial >= self.max_temperature {
            return Err(Error::Ecm {
                what: "initial temperature",
                reason: "must be below the maximum temperature".into(),
            });
        }
        Ok(())
    }
}

/// What the pack does when the power asked cannot be delivered within its limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum LimitPolicy {
    /// End the job with the reason.
    End,
    /// Deliver what the limits allow, record the shortfall, carry on (the pack being empty
    /// still ends the job).
    Derate,
}

/// The pack (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EcmPack {
    /// The cell every position of the pack holds (all alike).
    pub cell: Cell,
    /// Cells in series, in parallel.
    pub series: usize,
    /// Cells in parallel `p`.
    pub parallel: usize,
    /// Lumped thermal model of one cell.
    pub thermal: Thermal,
    /// Usable depth of discharge (0, 1]: the pack is empty at SOC `1 − DoD`.
    pub depth_of_discharge: f64,
    /// Capacity left, fraction of nominal (0, 1] (ageing).
    pub state_of_health: f64,
    /// Resistance growth factor ≥ 1 on every resistance (ageing).
    pub resistance_growth: f64,
    /// What the pack does at a limit: end the job or derate.
    pub policy: LimitPolicy,
    /// Longest sub-step, s: the current is constant within one.
    pub max_substep: f64,
}

impl EcmPack {
    /// A pack of typical cells ([`Cell::typical`], [`Thermal::typical`]), DoD 0.9, new, ending
    /// the job at a limit, 1 s sub-steps.
    pub fn typical(
        chemistry: Chemistry,
        capacity: f64,
        series: usize,
        parallel: usize,
    ) -> Result<Self, Error> {
        let pack = Self {
            cell: Cell::typical(chemistry, capacity)?,
            series,
            parallel,
            thermal: Thermal::typical(capacity),
            depth_of_discharge: 0.9,
            state_of_health: 1.0,
            resistance_growth: 1.0,
            policy: LimitPolicy::End,
            max_substep: 1.0,
        };
        pack.validate()?;
        Ok(pack)
    }

    /// Checks the cell, the thermal model and the pack's own inputs.
    pub fn validate(&self) -> Result<(), Error> {
        self.cell.validate()?;
        self.thermal.validate()?;
        for (what, n) in [
            ("cells in series", self.series),
            ("cells in parallel", self.parallel),
        ] {
            if n == 0 {
                return Err(Error::invalid(what, "be positive", 0.0));
            }
        }
        for (what, value) in [
            ("depth of discharge", self.depth_of_discharge),
            ("state of health", self.state_of_health),
        ] {
            if !(value > 0.0 && value <= 1.0) {
                return Err(Error::invalid(what, "lie in (0, 1]", value));
            }
        }
        if !(self.resistance_growth >= 1.0 && self.resistance_growth.is_finite()) {
            return Err(Error::Ecm {
                what: "resistance growth",
                reason: format!("must be at least 1, got {}", self.resistance_growth),
            });
        }
        if !(self.max_substep > 0.0 && self.max_substep.is_finite()) {
            return Err(Error::invalid(
                "sub-step (s)",
                "be positive",
                self.max_substep,
            ));
        }
        Ok(())
    }

    /// Number of cells.
    pub fn cells(&self) -> f64 {
        (self.series * self.parallel) as f64
    }

    /// Nominal energy, J: `s·p·Q·∫₀¹ OCV` (new cells, full window).
    pub fn nominal_energy(&self) -> f64 {
        self.cells() * self.cell.capacity * self.cell.ocv.integral(1.0)
    }

    /// Present capacity of one cell, C.
    fn capacity(&self) -> f64 {
        self.cell.capacity * self.state_of_health
    }
}

/// Why the pack limited or ended.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "limit", rename_all = "kebab-case")]
pub enum PackLimit {
    /// The usable energy ran out (SOC at the floor).
    Empty {
        /// State of charge reached (the floor `1 − DoD`).
        soc: f64,
    },
    /// The cell current needed exceeds the allowed current (A; derated by temperature).
    Current {
        /// Cell current the power needs, A.
        needed: f64,
        /// Cell current allowed, A.
        allowed: f64,
    },
    /// The cell voltage would fall below its minimum (V).
    Voltage {
        /// The cell's minimum terminal voltage, V.
        min_voltage: f64,
    },
    /// The cell reached its maximum temperature (K).
    Temperature {
        /// Cell temperature reached, K.
        temperature: f64,
        /// The cell's maximum temperature, K.
        max: f64,
    },
}

impl std::fmt::Display for PackLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PackLimit::Empty { soc } => {
                write!(f, "the pack is empty (SOC {:.1} %)", soc * 100.0)
            }
            PackLimit::Current { needed, allowed } => write!(
                f,
                "the cell current would be {needed:.1} A, above the {allowed:.1} A allowed"
            ),
            PackLimit::Voltage { min_voltage } => {
                write!(f, "the cell voltage would fall below {min_voltage:.2} V")
            }
            PackLimit::Temperature { temperature, max } => write!(
                f,
                "the cells reached {:.1} °C (limit {:.1} °C)",
                temperature - ZERO_CELSIUS,
                max - ZERO_CELSIUS
            ),
        }
    }
}

/// A limit met at a time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LimitEvent {
    /// s
    pub time: f64,
    /// Pack power asked, W.
    pub demanded_power: f64,
    /// The limit met.
    pub limit: PackLimit,
}

/// What the pack went through (pack level unless said otherwise).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EcmRun {
    /// s
    pub time: f64,
    /// State of charge at the end (fraction of the present capacity).
    pub soc: f64,
    /// Lowest state of charge of the run.
    pub min_soc: f64,
    /// Lowest and highest cell terminal voltage, V.
    pub min_cell_voltage: f64,
    /// Highest cell terminal voltage, V.
    pub max_cell_voltage: f64,
    /// Largest discharge and charge cell current, A (magnitudes).
    pub max_discharge_current: f64,
    /// Largest charge cell current, A (magnitude).
    pub max_charge_current: f64,
    /// Highest cell temperature, K.
    pub max_temperature: f64,
    /// Cell temperature at the end, K.
    pub temperature: f64,
    /// Energy out of the chemistry `∫OCV·I`, J (negative when charged on balance).
    pub chemical_energy: f64,
    /// Energy out of the terminals, J (net: discharge minus charge).
    pub terminal_energy: f64,
    /// Heat in `R₀` and in the RC resistors, J.
    pub series_loss: f64,
    /// Heat in the RC resistors, J.
    pub rc_loss: f64,
    /// Energy held in the RC capacitors now minus at the start, J.
    pub capacitor_energy_change: f64,
    /// Heat carried to the ambient, J.
    pub heat_to_ambient: f64,
    /// Discharge energy asked but not delivered (derating), J.
    pub shortfall_energy: f64,
    /// Charge offered but not taken (full or at a limit), J.
    pub spilled_energy: f64,
    /// Time spent derated, s.
    pub derated_time: f64,
    /// Time charge was offered while the cell was too cold to take it, s.
    pub cold_charge_time: f64,
    /// First derating.
    pub first_derating: Option<LimitEvent>,
    /// What ended the job, when the pack did.
    pub ended: Option<LimitEvent>,
    /// Charge through one cell, discharge plus charge, C (for ageing).
    pub cell_throughput: f64,
}

/// The pack in a run: state and record. Implements [`super::EnergySource`].
#[derive(Debug, Clone)]
pub struct EcmState {
    pack: EcmPack,
    charger: f64,
    /// SOC (fraction of the present capacity), RC voltages (V), temperature (K).
    soc: f64,
    rc_voltage: [f64; 2],
    temperature: f64,
    /// Cell current of the last sub-step, A.
    current: f64,
    /// (time, SOC, temperature) after each step, when recorded (for ageing).
    history: Option<Vec<super::ageing::HistorySample>>,
    run: EcmRun,
}

/// The exact response of one cell over a sub-step at constant current.
#[derive(Debug, Clone, Copy)]
struct Response {
    soc: f64,
    rc_voltage: [f64; 2],
    /// Terminal voltage at the end, V.
    voltage: f64,
    chemical: f64,
    delivered: f64,
    series_loss: f64,
    rc_loss: f64,
    capacitor_change: f64,
    /// dW/dI, J/A.
    slope: f64,
}

impl EcmState {
    /// A pack at `initial_soc` (within `[1 − DoD, 1]`), RC pairs relaxed, at its initial
    /// temperature; `charger` is the floating charge while anchored, W at the pack terminals.
    pub fn new(pack: &EcmPack, charger: f64, initial_soc: f64) -> Result<Self, Error> {
        pack.validate()?;
        if !(charger >= 0.0 && charger.is_finite()) {
            return Err(Error::invalid(
                "charger power (W)",
                "be zero or positive and finite",
                charger,
            ));
        }
        let floor = 1.0 - pack.depth_of_discharge;
        if !(initial_soc >= floor && initial_soc <= 1.0) {
            return Err(Error::InitialSocOutOfRange {
                soc: initial_soc,
                floor,
                dod: pack.depth_of_discharge,
            });
        }
        let v = pack.cell.ocv.voltage(initial_soc);
        let t = pack.thermal.initial;
        Ok(Self {
            pack: pack.clone(),
            charger,
            soc: initial_soc,
            rc_voltage: [0.0; 2],
            temperature: t,
            current: 0.0,
            history: None,
            run: EcmRun {
                time: 0.0,
                soc: initial_soc,
                min_soc: initial_soc,
                min_cell_voltage: v,
                max_cell_voltage: v,
                max_discharge_current: 0.0,
                max_charge_current: 0.0,
                max_temperature: t,
                temperature: t,
                chemical_energy: 0.0,
                terminal_energy: 0.0,
                series_loss: 0.0,
                rc_loss: 0.0,
                capacitor_energy_change: 0.0,
                heat_to_ambient: 0.0,
                shortfall_energy: 0.0,
                spilled_energy: 0.0,
                derated_time: 0.0,
                cold_charge_time: 0.0,
                first_derating: None,
                ended: None,
                cell_throughput: 0.0,
            },
        })
    }

    /// Records the time, SOC and cell temperature after every step (for [`super::ageing`]).
    pub fn with_history(mut self) -> Self {
        self.history = Some(vec![self.sample()]);
        self
    }

    /// The recorded history (empty unless [`EcmState::with_history`]).
    pub fn history(&self) -> &[super::ageing::HistorySample] {
        self.history.as_deref().unwrap_or(&[])
    }

    fn sample(&self) -> super::ageing::HistorySample {
        super::ageing::HistorySample {
            time: self.run.time,
            soc: self.soc,
            temperature: self.temperature,
        }
    }

    /// The record so far.
    pub fn run(&self) -> &EcmRun {
        &self.run
    }

    /// State of charge now (fraction of the present capacity).
    pub fn soc(&self) -> f64 {
        self.soc
    }

    /// Cell temperature now, K.
    pub fn temperature(&self) -> f64 {
        self.temperature
    }

    /// Cell current of the last sub-step, A (positive on discharge).
    pub fn current(&self) -> f64 {
        self.current
    }

    /// Voltages of the RC pairs now, V.
    pub fn rc_voltages(&self) -> [f64; 2] {
        self.rc_voltage
    }

    /// Cell terminal voltage at a cell current (A) now, V.
    pub fn cell_voltage(&self, current: f64) -> f64 {
        self.pack.cell.ocv.voltage(self.soc)
            - self.rc_voltage.iter().sum::<f64>()
            - current * self.r0()
    }

    /// The factor on every resistance now: the ageing's growth times the temperature's.
    fn resistance_factor(&self) -> f64 {
        self.pack.resistance_growth * self.pack.thermal.resistance_factor(self.temperature)
    }

    fn r0(&self) -> f64 {
        self.pack.cell.series_resistance * self.resistance_factor()
    }

    fn pairs(&self) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        let g = self.resistance_factor();
        self.pack
            .cell
            .rc_pairs
            .iter()
            .enumerate()
            .map(move |(k, rc)| (k, rc.resistance * g, rc.capacitance))
    }

    /// Exact response of one cell to a constant current `i` (A) for `h` (s).
    fn response(&self, i: f64, h: f64) -> Response {
        let q = self.pack.capacity();
        let ocv = &self.pack.cell.ocv;
        let soc1 = self.soc - i * h / q;
        let chemical = q * (ocv.integral(self.soc) - ocv.integral(soc1));
        let r0 = self.r0();
        let mut rc_voltage = [0.0; 2];
        let (mut int_v, mut rc_loss, mut capacitor_change, mut d_int_v) = (0.0, 0.0, 0.0, 0.0);
        for (k, r, c) in self.pairs() {
            let tau = r * c;
            let e = (-h / tau).exp();
            let one_minus = -(-h / tau).exp_m1();
            let v0 = self.rc_voltage[k];
            let a = i * r;
            let b = v0 - a;
            rc_voltage[k] = a + b * e;
            int_v += v0 * tau * one_minus + a * (h - tau * one_minus);
            d_int_v += r * (h - tau * one_minus);
            let int_v2 =
                a * a * h + 2.0 * a * b * tau * one_minus + b * b * 0.5 * tau * (1.0 - e * e);
            rc_loss += int_v2 / r;
            capacitor_change += 0.5 * c * (rc_voltage[k] * rc_voltage[k] - v0 * v0);
        }
        let series_loss = i * i * r0 * h;
        let delivered = chemical - i * int_v - series_loss;
        let voltage = ocv.voltage(soc1) - rc_voltage.iter().sum::<f64>() - i * r0;
        let slope = h * ocv.voltage(soc1) - int_v - i * d_int_v - 2.0 * i * r0 * h;
        Response {
            soc: soc1,
            rc_voltage,
            voltage,
            chemical,
            delivered,
            series_loss,
            rc_loss,
            capacitor_change,
            slope,
        }
    }

    /// Applies a response: state, thermal update, record.
    fn apply(&mut self, i: f64, h: f64, r: &Response) {
        let cells = self.pack.cells();
        self.current = i;
        self.soc = r.soc;
        self.rc_voltage = r.rc_voltage;
        let heat = r.series_loss + r.rc_loss;
        let th = self.pack.thermal;
        let t0 = self.temperature;
        let t1 = if th.cooling > 0.0 {
            let t_inf = th.ambient + heat / h / th.cooling;
            t_inf + (t0 - t_inf) * (-h * th.cooling / th.heat_capacity).exp()
        } else {
            t0 + heat / th.heat_capacity
        };
        self.temperature = t1;
        let run = &mut self.run;
        run.heat_to_ambient += cells * (heat - th.heat_capacity * (t1 - t0));
        run.time += h;
        run.soc = r.soc;
        run.min_soc = run.min_soc.min(r.soc);
        run.min_cell_voltage = run.min_cell_voltage.min(r.voltage);
        run.max_cell_voltage = run.max_cell_voltage.max(r.voltage);
        if i > 0.0 {
            run.max_discharge_current = run.max_discharge_current.max(i);
        } else {
            run.max_charge_current = run.max_charge_current.max(-i);
        }
        run.temperature = t1;
        run.max_temperature = run.max_temperature.max(t1);
        run.chemical_energy += cells * r.chemical;
        run.terminal_energy += cells * r.delivered;
        run.series_loss += cells * r.series_loss;
        run.rc_loss += cells * r.rc_loss;
        run.capacitor_energy_change += cells * r.capacitor_change;
        run.cell_throughput += i.abs() * h;
    }

    /// Drives one cell at a constant current (A, positive on discharge) for `dt` (s) in
    /// sub-steps, with no limit checked: for tests and comparisons against other models.
    pub fn apply_current(&mut self, current: f64, dt: f64) -> Result<(), Error> {
        if !(current.is_finite() && dt > 0.0 && dt.is_finite()) {
            return Err(Error::invalid(
                "current (A) or step (s)",
                "be a finite number",
                if current.is_finite() { dt } else { current },
            ));
        }
        let n = (dt / self.pack.max_substep).ceil().max(1.0);
        let h = dt / n;
        for _ in 0..n as usize {
            let r = self.response(current, h);
            self.apply(current, h, &r);
        }
        Ok(())
    }

    /// The largest discharge current (A) allowed now by the current limit and temperature.
    fn allowed_discharge(&self) -> f64 {
        let cell = &self.pack.cell;
        let base = cell.max_discharge_c_rate * self.pack.capacity() / 3600.0;
        base * self.temperature_factor()
    }

    fn allowed_charge(&self) -> f64 {
        if self.too_cold_to_charge() {
            return 0.0;
        }
        let cell = &self.pack.cell;
        cell.max_charge_c_rate * self.pack.capacity() / 3600.0 * self.temperature_factor()
    }

    fn too_cold_to_charge(&self) -> bool {
        self.temperature < self.pack.thermal.min_charge_temperature
    }

    /// 1 below the derating temperature, 0 at the maximum, linear between (derating policy);
    /// 1 under the ending policy (the maximum itself ends the job).
    fn temperature_factor(&self) -> f64 {
        let th = &self.pack.thermal;
        match self.pack.policy {
            LimitPolicy::End => 1.0,
            LimitPolicy::Derate => ((th.max_temperature - self.temperature)
                / (th.max_temperature - th.derate_temperature))
                .clamp(0.0, 1.0),
        }
    }

    /// Root of `f(i) = W(i) − target` on `[lo, hi]` where f changes sign (safeguarded Newton).
    fn solve_current(&self, target: f64, h: f64, mut lo: f64, mut hi: f64, guess: f64) -> f64 {
        let f = |i: f64| self.response(i, h);
        let mut i = guess.clamp(lo.min(hi), lo.max(hi));
        let sign_lo = (f(lo).delivered - target).signum();
        for _ in 0..100 {
            let r = f(i);
            let g = r.delivered - target;
            if g.abs() <= 1e-13 * target.abs().max(1e-9) {
                return i;
            }
            if g.signum() == sign_lo {
                lo = i;
            } else {
                hi = i;
            }
            let newton = i - g / r.slope;
            let inside = (newton - lo) * (newton - hi) < 0.0;
            let next = if r.slope != 0.0 && inside {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if next == i {
                return i;
            }
            i = next;
        }
        i
    }

    /// Largest current in `[0, cap]` (or smallest in `[cap, 0]` when charging) keeping the end
    /// voltage within `bound` (below for charge, above for discharge): bisection.
    fn voltage_cap(&self, h: f64, cap: f64, bound: f64) -> f64 {
        let ok = |i: f64| {
            let v = self.response(i, h).voltage;
            if cap > 0.0 { v >= bound } else { v <= bound }
        };
        if ok(cap) {
            return cap;
        }
        let (mut good, mut bad) = (0.0, cap);
        for _ in 0..200 {
            let mid = 0.5 * (good + bad);
            if mid == good || mid == bad {
                break;
            }
            if ok(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    }

    /// One sub-step at a pack terminal power (W, positive out). Returns false once ended.
    fn substep(&mut self, power: f64, h: f64) -> bool {
        let cells = self.pack.cells();
        let target = power / cells * h;
        let q = self.pack.capacity();
        let floor = 1.0 - self.pack.depth_of_discharge;
        let th = self.pack.thermal;
        if self.temperature >= th.max_temperature && self.pack.policy == LimitPolicy::End {
            let limit = PackLimit::Temperature {
                temperature: self.temperature,
                max: th.max_temperature,
            };
            return self.end(power, limit);
        }
        if power == 0.0 {
            let r = self.response(0.0, h);
            self.apply(0.0, h, &r);
            return true;
        }
        let e = self.cell_voltage(0.0);
        let p_cell = power / cells;
        let r0 = self.r0();
        let disc = e * e - 4.0 * r0 * p_cell;
        let guess = if disc > 0.0 {
            2.0 * p_cell / (e + disc.sqrt())
        } else {
            e / (2.0 * r0)
        };
        if power > 0.0 {
            // Discharge: the current cap from the limits, then the voltage and SOC.
            let allowed = self.allowed_discharge();
            let soc_cap = ((self.soc - floor) * q / h).max(0.0);
            let cap = allowed.min(soc_cap);
            let cap = self.voltage_cap(h, cap, self.pack.cell.min_voltage);
            let at_cap = self.response(cap, h);
            if at_cap.delivered >= target {
                let i = self.solve_current(target, h, 0.0, cap, guess);
                let r = self.response(i, h);
                self.apply(i, h, &r);
                return true;
            }
            // Not deliverable: which limit bound first.
            let limit = if cap < allowed.min(soc_cap) {
                PackLimit::Voltage {
                    min_voltage: self.pack.cell.min_voltage,
                }
            } else if soc_cap <= allowed {
                PackLimit::Empty { soc: self.soc }
            } else {
                // The current the power needs, from the quadratic at the sub-step's start.
                PackLimit::Current {
                    needed: guess,
                    allowed,
                }
            };
            if matches!(limit, PackLimit::Empty { .. }) || self.pack.policy == LimitPolicy::End {
                // Deliver what can be delivered over the sub-step when empty, then stop.
                if matches!(limit, PackLimit::Empty { .. }) && cap > 0.0 {
                    self.apply(cap, h, &at_cap);
                }
                return self.end(power, limit);
            }
            self.apply(cap, h, &at_cap);
            self.run.shortfall_energy += cells * (target - at_cap.delivered);
            self.run.derated_time += h;
            if self.run.first_derating.is_none() {
                self.run.first_derating = Some(LimitEvent {
                    time: self.run.time - h,
                    demanded_power: power,
                    limit,
                });
            }
            true
        } else {
            // Charge (floating charge or regeneration): take what the limits allow.
            if self.too_cold_to_charge() {
                self.run.cold_charge_time += h;
            }
            let allowed = self.allowed_charge();
            let soc_cap = ((1.0 - self.soc) * q / h).max(0.0);
            let cap = -allowed.min(soc_cap);
            let cap = self.voltage_cap(h, cap, self.pack.cell.max_voltage);
            let at_cap = self.response(cap, h);
            if at_cap.delivered <= target {
                let i = self.solve_current(target, h, cap, 0.0, guess);
                let r = self.response(i, h);
                self.apply(i, h, &r);
            } else {
                self.apply(cap, h, &at_cap);
                self.run.spilled_energy += cells * (at_cap.delivered - target);
            }
            true
        }
    }

    fn end(&mut self, power: f64, limit: PackLimit) -> bool {
        if self.run.ended.is_none() {
            self.run.ended = Some(LimitEvent {
                time: self.run.time,
                demanded_power: power,
                limit,
            });
        }
        false
    }

    /// Draws a pack terminal power `load` (W, negative when regenerating) for `dt` (s), the
    /// floating charge on when `anchored`. Returns the SOC after the step, `None` once the pack
    /// has ended the job (see [`EcmRun::ended`] for why).
    pub fn step(&mut self, load: f64, dt: f64, anchored: bool) -> Result<Option<f64>, Error> {
        if !load.is_finite() {
            return Err(Error::invalid("load (W)", "be a finite number", load));
        }
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::invalid("time step (s)", "be positive", dt));
        }
        if self.run.ended.is_some() {
            return Ok(None);
        }
        let net = load - if anchored { self.charger } else { 0.0 };
        let n = (dt / self.pack.max_substep).ceil().max(1.0);
        let h = dt / n;
        let mut going = true;
        for _ in 0..n as usize {
            if !self.substep(net, h) {
                going = false;
                break;
            }
        }
        self.record_history();
        Ok(going.then_some(self.soc))
    }

    fn record_history(&mut self) {
        let sample = self.sample();
        if let Some(history) = &mut self.history
            && history.last().is_none_or(|s| s.time < sample.time)
        {
            history.push(sample);
        }
    }

    /// [`EcmState::step`] if the pack delivers the whole step without ending the job: the step
    /// is run on a copy of the pack (without its history), which replaces the pack when it
    /// lasted; otherwise nothing changes and None is returned.
    pub fn step_whole(&mut self, load: f64, dt: f64, anchored: bool) -> Option<f64> {
        let history = self.history.take();
        let mut trial = self.clone();
        self.history = history;
        let soc = trial.step(load, dt, anchored).ok().flatten()?;
        trial.history = self.history.take();
        trial.record_history();
        *self = trial;
        Some(soc)
    }
}

/// The pack as the job's energy source: each call is one [`EcmState::step`]. A refused step
/// reads as a source that cannot deliver.
impl super::EnergySource for EcmState {
    fn draw(&mut self, power: f64, dt: f64, anchored: bool) -> Option<f64> {
        self.step(power, dt, anchored).ok().flatten()
    }

    fn draw_whole(&mut self, power: f64, dt: f64, anchored: bool) -> Option<f64> {
        self.step_whole(power, dt, anchored)
    }

    fn stop(&self) -> Option<LimitEvent> {
        self.run.ended
    }
}

#[cfg(test)]
mod tests;
