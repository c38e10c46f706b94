"""The one plotting package: every figure the library draws is built here.

matplotlib is imported inside the functions (Agg backend; nothing configured at import),
so importing a study or the command line does not load it. Modules, by topic:

* :mod:`~ridecomfort_mj.plotting.core` - the figure factory and shared helpers;
* :mod:`~ridecomfort_mj.plotting.passenger` - the seated passenger (Chapter 2);
* :mod:`~ridecomfort_mj.plotting.vehicle` - the car and the road (Chapter 3);
* :mod:`~ridecomfort_mj.plotting.standards` - the comfort standards (Chapter 4);
* :mod:`~ridecomfort_mj.plotting.metrics` - ``ridecomfort metrics`` (signals, spectra);
* :mod:`~ridecomfort_mj.plotting.evaluation` - ``ridecomfort evaluate``;
* :mod:`~ridecomfort_mj.plotting.effort` - the equal-effort control study;
* :mod:`~ridecomfort_mj.plotting.control` - the active-seat studies (Figs. 40-47, 49, 54);
* :mod:`~ridecomfort_mj.plotting.sweeps` - Pareto fronts and carpet plots of the sweeps.

Figure functions return a matplotlib ``Figure`` (``*_figure``) or write PNGs atomically
through :func:`ridecomfort_mj.io.save_figure` and return their paths (``plot_*``,
``write_*``). Studies' typed results draw themselves with ``result.plot(out_dir)``, which
calls into this package.
"""
