"""Mass budget of the tether system (manual §0.4.6, eq. 65): m_T = m_c + m_i + m_deploy + m_HC +
m_power.

The BETs partners' scaling laws that BETsMA implements are not published in our references. These
are transparent parametric laws instead; every coefficient is an assumption stated here, and every
one can be overridden in the mission file's ``[masses]`` section (same names).

- Conductive tape and inert tether: ρ L w h of each (exact).
- Deployer (the tip mass): a reel (spool and brake) ``reel_mass_per_tether_mass`` × stored mass
  (0.5: a spool and brake about half the tether they hold, typical of tape reels), an outer shell
  ``shell_mass_kg`` + ``shell_mass_per_tether_mass`` × stored mass (1.5 kg + 0.3), and deployer
  electronics ``deployer_electronics_kg`` (1.0 kg).
- Hollow cathode: dry mass ``hc_dry_mass_kg`` (0.5 kg: cathode, keeper and flow control of a
  small ≤ 5 A cathode), xenon flow ``hc_flow_sccm`` (1 sccm = 0.0983 mg/s of xenon, the low end of
  the 1–5 sccm of small hollow cathodes, Goebel & Katz, *Fundamentals of Electric Propulsion*,
  2008, ch. 6) while the current flows, plus a tank of ``tank_mass_per_xenon_mass`` (0.2) of the
  xenon it holds; one cathode per end with two cathodes.
- Power system, sized by the peak power P = I_max × V_bus (the power processed at the bus
  voltage): converter ``converter_kg_per_kW`` × P (3 kg/kW, ≈ 330 W/kg, space DC/DC converters),
  harvester ``harvester_kg_per_kW`` × P (2 kg/kW), battery P/(charge rate) / ``battery_Wh_per_kg``
  (capacity P/C at the given C-rate, 100 Wh/kg at battery level), supply of the cathode keeper and
  heater ``supply_mass_kg`` (0.5 kg), power dump (a shunt able to dissipate I_max × V_max)
  ``dump_kg_per_kW`` (1 kg/kW), enclosure ``enclosure_fraction`` (0.2) of the electronics above.

Sanity anchors (not targets): the manual's example is 3.82 % of 500 kg with the conductive tape
at 0.74 %; the E.T.PACK deorbit kit weighs 24 kg with a 500 m tether.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

XENON_MG_PER_S_PER_SCCM = 0.0983
"""1 sccm of xenon (131.29 g/mol, 22414 sccm per mol at STP) in mg/s."""


@dataclass(frozen=True)
class MassLaws:
    """Coefficients of the parametric mass laws (see module doc for each one's assumption)."""

    reel_mass_per_tether_mass: float = 0.5
    shell_mass_kg: float = 1.5
    shell_mass_per_tether_mass: float = 0.3
    deployer_electronics_kg: float = 1.0
    hc_dry_mass_kg: float = 0.5
    hc_flow_sccm: float = 1.0
    tank_mass_per_xenon_mass: float = 0.2
    converter_kg_per_kW: float = 3.0
    harvester_kg_per_kW: float = 2.0
    battery_Wh_per_kg: float = 100.0
    supply_mass_kg: float = 0.5
    dump_kg_per_kW: float = 1.0
    enclosure_fraction: float = 0.2


@dataclass(frozen=True)
class MassBudget:
    """Masses [kg] of every subsystem (the manual's summary columns), their total and fraction."""

    satellite: float
    conductive_tether: float
    inert_tether: float
    insulation: float
    reel: float
    outer_shell: float
    deployer_electronics: float
    hollow_cathode_dry: float
    xenon: float
    xenon_tank: float
    batteries: float
    converter: float
    harvester: float
    power_supply: float
    power_dump: float
    power_enclosure: float

    @property
    def deployer(self) -> float:
        return self.reel + self.outer_shell + self.deployer_electronics

    @property
    def hollow_cathode(self) -> float:
        """Wet mass: dry + xenon + tank."""
        return self.hollow_cathode_dry + self.xenon + self.xenon_tank

    @property
    def power_system(self) -> float:
        return (
            self.batteries
            + self.converter
            + self.harvester
            + self.power_supply
            + self.power_dump
            + self.power_enclosure
        )

    @property
    def total(self) -> float:
        """m_T (manual eq. 65)."""
        return (
            self.conductive_tether
            + self.inert_tether
            + self.insulation
            + self.deployer
            + self.hollow_cathode
            + self.power_system
        )

    @property
    def fraction(self) -> float:
        """m_T / M_S."""
        return self.total / self.satellite

    def as_dict(self) -> dict[str, float]:
        out = {f"{k}_kg": v for k, v in asdict(self).items()}
        out.update(
            deployer_kg=self.deployer,
            hollow_cathode_wet_kg=self.hollow_cathode,
            power_system_kg=self.power_system,
            tether_system_kg=self.total,
            tether_system_fraction=self.fraction,
        )
        return out


MASS_BARS: tuple[tuple[str, str], ...] = (
    ("conductive_tether_kg", "conductive tether"),
    ("inert_tether_kg", "inert tether"),
    ("deployer_kg", "deployer"),
    ("hollow_cathode_wet_kg", "hollow cathode"),
    ("power_system_kg", "power system"),
    ("tether_system_kg", "total"),
)
"""The subsystems a mass chart shows (keys of :meth:`MassBudget.as_dict`, labels), the total
last: the manual's Figs. 4 and 17."""


def mass_budget(
    *,
    satellite_kg: float,
    conductive_kg: float,
    inert_kg: float,
    hollow_cathodes: int,
    current_on_time_s: float,
    max_current_A: float,
    max_voltage_V: float,
    bus_voltage_V: float,
    battery_charge_rate: float,
    insulation_kg: float = 0.0,
    laws: MassLaws = MassLaws(),
) -> MassBudget:
    """The budget for a tether system that carried current for ``current_on_time_s`` seconds
    with peak current and voltage ``max_current_A``, ``max_voltage_V`` (``insulation_kg``: the
    film of an insulated segment, stored on the reel with the tape)."""
    stored = conductive_kg + inert_kg + insulation_kg
    xenon = laws.hc_flow_sccm * XENON_MG_PER_S_PER_SCCM * 1e-6 * current_on_time_s
    p_kw = max_current_A * bus_voltage_V / 1e3
    electronics = {
        "converter": laws.converter_kg_per_kW * p_kw,
        "harvester": laws.harvester_kg_per_kW * p_kw,
        "batteries": p_kw * 1e3 / battery_charge_rate / laws.battery_Wh_per_kg,
        "power_supply": laws.supply_mass_kg,
        "power_dump": laws.dump_kg_per_kW * max_current_A * max_voltage_V / 1e3,
    }
    return MassBudget(
        satellite=satellite_kg,
        conductive_tether=conductive_kg,
        inert_tether=inert_kg,
        insulation=insulation_kg,
        reel=laws.reel_mass_per_tether_mass * stored,
        outer_shell=laws.shell_mass_kg + laws.shell_mass_per_tether_mass * stored,
        deployer_electronics=laws.deployer_electronics_kg,
        hollow_cathode_dry=hollow_cathodes * laws.hc_dry_mass_kg,
        xenon=xenon,
        xenon_tank=laws.tank_mass_per_xenon_mass * xenon,
        power_enclosure=laws.enclosure_fraction * sum(electronics.values()),
        **electronics,
    )
