"""Comfort metrics: ISO 2631-1, BS 6841, VDI 2057, absorbed power and the ARC index.

Submodules (import them directly; nothing heavy happens at import):

* :mod:`~ridecomfort_mj.metrics.weighting` — ``apply_weighting(x, fs, "Wk", variant="iso")``,
  ``analog_response``, ``digital_sos``, ``get_weighting``; variants ``"iso"``,
  ``"bs6841"``, ``"dissertation"`` (spec Eq. 74/76).
* :mod:`~ridecomfort_mj.metrics.iso2631` — ``weighted_rms``, ``running_rms``, ``mtvv``,
  ``vdv``, ``crest_factor``, ``msdv``, ``vibration_total_value`` and the factor tables,
  ``comfort_reactions``, ``health_guidance_zone``.
* :mod:`~ridecomfort_mj.metrics.bs6841` — ``weighted_signals``, ``vdv``, ``combined_vdv``,
  ``quartic_mean_eq77``.
* :mod:`~ridecomfort_mj.metrics.vdi2057` — the K of the withdrawn VDI 2057:1987:
  ``k_value``, ``k_value_dissertation`` (spec Eq. 78–79; ``form="spectral"`` or
  ``"line_sum"``), ``interpret_k``.
* :mod:`~ridecomfort_mj.metrics.absorbed_power` — ``absorbed_power(a_z, fs)`` (vertical,
  Pradko & Lee, filter from Project Chrono) and the 6 W limit.
* :mod:`~ridecomfort_mj.metrics.arc` — ``energies``, ``arc_weights``, ``arc_running``,
  ``arc_total``, ``arc_nine_term`` (spec Eq. 80–84).
* :mod:`~ridecomfort_mj.metrics.measured` — ``read_measured_csv``, ``evaluate``,
  ``compute_metrics`` (every metric of a seat record at once).
* :mod:`~ridecomfort_mj.metrics.locations` — ``evaluate_locations`` (seat pad, seat back,
  feet, overall a_v), ``seat_transmissibility`` (SEAT %).
* :mod:`~ridecomfort_mj.metrics.octave` — ``third_octave_rms`` (IEC 61260-1 band filters).
* :mod:`~ridecomfort_mj.metrics.passenger_response` — ``arc_summary`` (ARC and disc
  deflections of any passenger run).

See ``docs/metrics.md`` for formulas, sources and measured accuracy.
"""
