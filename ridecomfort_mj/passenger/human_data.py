"""Published seated-human biodynamic data the passenger is validated against, each number
with its source.

Only figures read in a public source are here (docs/passenger.md, "Validation against
seated-human data", says how they were found and what could not be sourced). The ISO
5982:2001 corridor values (apparent mass magnitude and phase, seat-to-head
transmissibility) are not public: the standard's text could not be read, so no ISO 5982
corridor is drawn and no magnitude range is tested; the peak-frequency ranges below are.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class PublishedRange:
    """A closed range [low, high] of a published quantity, with unit and source.

    Attributes
    ----------
    quantity : str
        What is measured.
    low, high : float
        The range's bounds, in `unit`.
    unit : str
        Unit of `low` and `high` (e.g. ``"Hz"``).
    source : str
        Full reference and the quoted passage.
    conditions : str
        Subjects, posture, seat and excitation of the measurement.
    citation : str
        Short form for plot legends.
    """

    quantity: str
    low: float
    high: float
    unit: str
    source: str
    conditions: str
    citation: str  # short form for plot legends


APPARENT_MASS_PEAK_FREQUENCY_HZ = PublishedRange(
    "vertical apparent-mass peak (primary resonance) frequency",
    4.0,
    6.5,
    "Hz",
    "Maeda S., Mansfield N.J., 'Comparison of the apparent mass during exposure to "
    "whole-body vertical vibration between Japanese subjects and ISO 5982 standard', "
    "Industrial Health 43(3):436-440, 2005 (abstract: 'peaked in the 4-6.5 Hz range')",
    "12 male subjects, upright, no backrest contact, random vertical vibration 1-20 Hz "
    "at 1.0 m/s^2 r.m.s., rigid seat",
    "Maeda & Mansfield 2005",
)
"""Peak frequency of the seated vertical apparent mass, 12 subjects' range."""

APPARENT_MASS_PEAK_FREQUENCY_OTHER_STUDIES_HZ = PublishedRange(
    "vertical apparent-mass fundamental frequency, most other studies",
    4.5,
    5.0,
    "Hz",
    "Maeda & Mansfield 2005 (Industrial Health 43(3):436-440), abstract: 'the reported "
    "range of fundamental frequencies (4.5-5 Hz) in most other studies'",
    "as summarised by Maeda & Mansfield; various conditions",
    "other studies, per Maeda & Mansfield 2005",
)

SEAT_TO_HEAD_PEAK_FREQUENCY_ELASTIC_SEAT_HZ = PublishedRange(
    "vertical seat-to-head transmissibility primary peak frequency, elastic seat",
    3.5,
    4.5,
    "Hz",
    "Zhang X., Chen X., Duan Y., Shi H., Sun S., 'The vertical, fore-and-aft, and lateral "
    "seat-to-head transmissibility on an elastic seat: influences of the cross-axis "
    "coupling, the vibration magnitude and the backrest', Acta of Bioengineering and "
    "Biomechanics, doi:10.37190/abb/215780 (abstract: primary peaks 'approximately at "
    "4 Hz'); the +-0.5 Hz width is assumed: 'approximately' read as the 1/3-octave "
    "band around 4 Hz",
    "14 subjects on an elastic seat, vertical excitation 1-15 Hz at 0.2-0.8 m/s^2 r.m.s., "
    "with and without backrest contact",
    "Zhang et al., elastic seat",
)
"""Primary peak of the vertical seat-to-head transmissibility on an elastic seat (like
ours: the spec's hip cushion is compliant). The width is assumed (see the source)."""

RANGES = (
    APPARENT_MASS_PEAK_FREQUENCY_HZ,
    APPARENT_MASS_PEAK_FREQUENCY_OTHER_STUDIES_HZ,
    SEAT_TO_HEAD_PEAK_FREQUENCY_ELASTIC_SEAT_HZ,
)


def in_range(value: float, rng: PublishedRange) -> bool:
    """Whether `value` lies in the closed range `rng`.

    Parameters
    ----------
    value : float
        The model's figure, in ``rng.unit``.
    rng : PublishedRange
        The published range.

    Returns
    -------
    bool
        ``rng.low <= value <= rng.high`` (bounds included).

    Examples
    --------
    Maeda & Mansfield (2005) found the seated apparent mass peaking at 4-6.5 Hz; the
    4.5-5 Hz of most other studies lies inside that range:

    >>> from ridecomfort_mj.passenger import human_data as hd
    >>> r = hd.APPARENT_MASS_PEAK_FREQUENCY_HZ
    >>> (r.low, r.high, r.unit)
    (4.0, 6.5, 'Hz')
    >>> hd.in_range(6.5, r), hd.in_range(3.9, r)
    (True, False)
    >>> o = hd.APPARENT_MASS_PEAK_FREQUENCY_OTHER_STUDIES_HZ
    >>> hd.in_range(o.low, r) and hd.in_range(o.high, r)
    True
    """
    return rng.low <= value <= rng.high


def as_dict() -> dict:
    """All published ranges, JSON-ready, by quantity.

    Returns
    -------
    dict of str to dict
        For each range of :data:`RANGES`, its fields (``low``, ``high`` in ``unit``, the
        source...).

    Examples
    --------
    Zhang et al. report the elastic seat's seat-to-head peak at about 4 Hz (width
    assumed, ±0.5 Hz):

    >>> from ridecomfort_mj.passenger import human_data as hd
    >>> d = hd.as_dict()
    >>> len(d)
    3
    >>> e = d[hd.SEAT_TO_HEAD_PEAK_FREQUENCY_ELASTIC_SEAT_HZ.quantity]
    >>> e["low"], e["high"], e["unit"]
    (3.5, 4.5, 'Hz')
    """
    return {r.quantity: asdict(r) for r in RANGES}
