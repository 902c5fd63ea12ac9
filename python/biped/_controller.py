"""biped.Controller: the base class of controllers written in Python."""


class Controller:
    """A controller written in Python, run by the C++ loop beside the built-in ones.

    Subclass it and implement ``compute(t, q, dq, ref)``: ``t`` the time (s),
    ``q`` and ``dq`` the plant's relative angles and rates (numpy arrays of 5,
    ankle q0 first), ``ref`` a biped.Reference (``ref.q``, ``ref.dq``,
    ``ref.ddq``, ``ref.phase``). Return the four joint torques u1..u4 (N m;
    the ankle is unactuated). ``reset()`` is called at the start of every run.

    compute is called at every RK4 stage in continuous mode (four times per
    step) and once per sample in sampled mode, so keep state updates to
    ``reset`` or to sampled mode. Pass an instance as
    ``biped.run(scenario, controllers={"mine": MyController()})``.
    """

    def reset(self):
        """Called at the start of each run (each trial, each walk). Default: nothing."""

    def compute(self, t, q, dq, ref):
        """The torques u1..u4 (4 numbers, N m) at time t and state (q, dq)."""
        raise NotImplementedError("biped.Controller subclasses implement compute(t, q, dq, ref)")
