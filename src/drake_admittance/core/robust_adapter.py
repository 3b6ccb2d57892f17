"""The ``robust`` strategy: the paper's detection and tank-paid adaptation, run as events.

Same structure as the paper (see :mod:`drake_admittance.core.detector` and
:mod:`drake_admittance.core.adapter`): ψ of eq. (9) is compared against the tuned ε, the inertia
rises from the energy tank with ``d = R_d m`` (eq. 25), the forgetting factor brings it back to
``m(0)``, and no tick ever spends more than eq. (22) with the adapter's guards allows — so the
tank's promise (``T ≥ δ``, no ``deficit`` while ``|F_j| ≤ d_j Ẋ_j``) and the port's passivity
hold by the same argument. What changes is *when* and *how much* it spends; each mechanism
answers a measurement (each one's figures are below; ``docs/strategies.md`` lists the options):

1. **One burst, one event** (``hold_off``). The paper adds ``s`` on *every* tick with
   ``ψ > ε``. At a useful (low) ε, ψ stays above ε for tens of consecutive ticks — partly the
   adaptation's own doing: a jump of ``m`` changes the admittance's reference acceleration at
   once — and the inertia runs away (fig2 at ε = 0.25: 93 detections, 106 kg). Here a
   detection starts an *event* only when no event started in the last ``hold_off`` seconds;
   detections inside the hold-off are the same burst and the step's own transient, and are
   ignored. ``hold_off`` is about half a period of the 4–5 Hz oscillation this loop develops
   (measured on fig2 without adaptation), the time the step needs to show in ψ.
   A detection starts an event only if the ψ components also carry content in the
   oscillation band (``oscillation_band``, ``band_fraction``): each component ``r_j`` is
   high-passed (2nd-order Butterworth at 3 Hz) and averaged in power (below), and an event
   needs ``sqrt(Σ_j p_j) ≥ band_fraction · ε``. ψ is a tracking error: a fast hand, or the
   robot catching up with the hand while its inertia returns, raises it at < 1.5 Hz without
   any oscillation. Measured at the first tick of each detection run (fig2_robust,
   slow_sudden, stiff4000 at ε = 0.127): the band's RMS was 0.22–2.1 ε at every stiffening,
   0.06 ε at the one relaxed detection (fig2, the robot returning from 15 kg). So the
   band is part of what this detector reports: ``detected`` is ψ > ε *with* the band's RMS
   ≥ ``band_fraction · ε``. On held-out runs written after the tuning (x, y; z; x and rz)
   ψ passed ε by 0–7 % on 21–44 relaxed ticks while a robot 2–4 times ``m(0)`` returned
   and the hand ran ahead of it (envelope 0.6–4.6 mm/s, band below the gate): no
   oscillation, no event, and no longer counted as a detection. On the decay (a step held,
   the dwell over) the gate is ``wake_fraction · ε`` (mechanism 13's level, 0.2) if that is
   higher: a relaxed decay's band reaches 0.10–0.19 ε by itself, and on a held-out 600 →
   4000 N/m arm (m(0) = 1.5 kg) a relaxed detection at ψ = 1.03 ε with the band at 0.15 ε,
   1 s after the last relaxation, sent the robot back to 15 kg (mechanism 10) and it was
   not back by the end of the run; with the gate, 2.52 s. No ``compare`` row moves.
2. **A step sized to the oscillation** (``step_ratio``). An event sets a *target*
   ``m* = ρ m`` on the DOFs that oscillate. The oscillation of an admittance coupled to a
   stiff arm is set by ``K_h/m`` (its frequency is ``≈ sqrt(K_h/m)``), so what stops it is a
   *factor* on ``m``, not a fixed number of kilograms: a fixed step is too small at 4000 N/m
   and too large at 1500 N/m. The adapter then climbs to ``m*`` at the rate eq. (22) allows
   (a few ticks; ``m̄`` caps each tick), so each tick stays within the tank's budget.
   ``max_inertia`` caps ``m*`` (a robot that becomes a brick is no solution).
3. **The budget goes where the oscillation is** (allocation). Eq. (22) splits the tank's
   energy with fixed weights α: with three active DOFs each gets a third of the step,
   whatever DOF actually oscillates. Here each active DOF keeps the power of its ψ component
   ``r_j = (ẍ̄_j − ẍ_j)/Ẍ_j + R_d,j (ẋ̄_j − ẋ_j)/Ẋ_j`` in the oscillation band
   (high-passed, squared and exponentially averaged over ``component_time_constant``), so
   a DOF's own slow tracking error does not count; an event raises the DOFs holding at least
   ``share_floor`` of the largest component power, and eq. (22)'s weights become their
   shares of that power (non-negative, summing to 1, zero elsewhere). With one active DOF
   this is α = e_j.
4. **Hold, then forget** (``dwell``). The forgetting factor of eq. (24) starts pulling the
   inertia down on the very next tick, while the arm is still stiff: the oscillation
   returns, is detected again, and hovers at the detection level (a 5–7 mm/s residual and
   a 1–1.7 s settle with the paper's adapter at a low ε). Here ``Δm`` is held for ``dwell``
   seconds after the last event and only then decays by ``β`` per period back to ``m(0)``.
   ``dwell`` plus the decay is what keeps the robot heavy after the arm relaxes, so both are
   chosen to bring ``m`` back within 5 % of ``m(0)`` in under 3 s after a stiffening ends.
5. **A return the user does not feel as a jolt** (``return_acceleration``). While the robot
   is heavy the hand runs ahead of it and holds a force ``F`` (12 N with a relaxed 250 N/m arm
   on fig2); as ``m`` falls, the admittance's steady speed ``F/(R_d m)`` rises and the robot
   accelerates to catch up. Decaying 15 kg with τ = 0.25 s did that at ≈ 0.9 m/s², enough
   for ψ (a tracking error) to pass a low ε with the arm relaxed: a new event, and the robot
   heavy again (fig2 at ε = 0.127: 86 relaxed detections). The decrease per period is
   therefore limited so that ``F_j/(R_d,j m_j)`` changes by at most
   ``return_acceleration · h``: ``|Δm_j| ≤ a_r h R_d,j m_j² / |F_j|``; and it pauses on any
   tick with ``ψ ≥ quiet_fraction · ε``. The robot, light again, catches up with a hand that
   ran ahead and then turns with it: on fig2 that alone took ψ to 0.17 > ε = 0.127 at
   1.7 kg, 1.5 s after the arm relaxed. Pausing the return while ψ is three quarters of the
   way to ε keeps the return itself from looking like an oscillation (0.75 ε = 0.095 on fig2
   lies above the 0.078 its relaxed hand reaches at ``m(0)``, so a calm return never waits).
   With ``a_r`` = 0.3 m/s² fig2 still had 102 relaxed ticks with ψ > ε (no event) as the
   robot, back at 2.5–4 kg, met the hand's reversal; with 0.15 m/s²: none, and 15 kg back
   within 5 % of ``m(0)`` 2.94 s after the arm relaxed.
   On a rotational DOF the limit is ``return_angular_acceleration`` [rad/s²], 1.5 rad/s²
   (0.15 m/s² at the 0.1 m grip radius the metrics use): the translational 0.15 read as
   rad/s² made the return of ``rz`` from 0.45 kg·m² (τ = 1 N·m) take longer than the run.
6. **Repeat a step only for an oscillation it did not stop** (``renewal_fraction``). While a
   step is held (``Δm_j > 5 %`` of ``m(0)`` on some DOF), a detection starts a new event
   only on the DOFs whose band power is back at ``renewal_fraction²`` times its peak since
   the last event — an oscillation that kept growing, or came back as strong. A step that
   worked leaves a decaying oscillation whose ψ can stay above ε for a while (and a fast
   stiffening rings without being unstable); repeating the step on it is what sent fig2
   (first episode), ``unseen`` and ``slow_sudden`` to the 15 kg cap (4.5 → 13.5 kg, 9 times
   what 1500 N/m needs). On ``rz`` the wrist's position loop yields to the hand, so a heavier
   admittance only *raises* ψ (a tracking error, no oscillation): without this rule the
   inertia climbed to its 1 kg·m² cap at the stiffening's own transients and the
   tracking error kept ψ above ε with the arm relaxed (1168 relaxed detections); with it,
   0.45 kg·m² and none. The peak is taken per DOF so that a strong burst on one DOF does
   not block the step another still needs (held-out 3-DOF run with y at 3500 N/m: x
   kept oscillating at 12 mm/s with a shared peak, 0.5 mm/s per DOF). As the step is given
   back the peak shrinks in proportion (``P_j ← P_j Δm'_j/Δm_j``): a new stiffening while the
   last step is still returning (``unseen``: the second episode begins 2 s after the first)
   must not have to outgrow the first episode's oscillation (57 mm/s with a fixed peak).
   The peak also **forgets** with the time constant ``peak_memory`` (1 s:
   ``P_j ← max(P_j e^{−h/τ_P}, p_j)``): a step can stop an oscillation's growth without
   stopping the oscillation, which then rings on below its post-event peak — ψ stays near ε,
   so the return pauses (mechanism 5), and the power never gets back to the peak, so no step
   follows either. Measured on the stability chart's 4000 N/m, ``m(0)`` = 0.5 kg cell: with a
   peak that never forgets, 4.5 kg held from 0.6 s to the hold's end with 432 detections and
   a 13.4 mm/s residual; with 1 s, a second step and 0.48 mm/s. The same lock-up left
   ``unseen_mild`` (646 → 0 relaxed false-detection ticks) and ``unseen`` (661 → 126)
   detecting against a robot that neither stepped nor returned. 0.3 s forgets too fast: on
   ``rz`` (whose ψ is a tracking error, see above) the inertia climbed to its cap again
   (687 relaxed detections). "Back at" means ``renewal_fraction`` = 0.9 of the peak's RMS:
   on ``unseen``'s first, fast stiffening (2500 N/m in 0.15 s) the 1.5 kg oscillation's band
   RMS was at 0.26 ε against a peak of 0.27 ε when the hold-off ended (1.64 s, ψ at
   1.53 ε, the arm still stiffening), dipped, and the step came only at 1.71 s with the band
   at 1.1 ε: 47 mm/s, settle 1.01 s. With 0.9 the step comes at 1.64 s: 29.5 mm/s, settle
   0.67 s, residual 2.3 mm/s; ``xyz`` takes a third step (4.5 → 13.5 kg; 22.5 → 21.5 mm/s,
   settle 0.48 → 0.35 s); no other ``compare`` figure moves.
7. **A surge does not wait for the hold-off** (``surge_ratio``, ``surge_delay``). When the
   band's RMS reaches ``surge_ratio`` (2) times its value at the last event, the step taken
   was too small for how fast the oscillation grows, and the next event may start after
   ``surge_delay`` (20 ms) instead of ``hold_off``, on any active DOF. (Also requiring the
   band power at its peak, as in mechanism 6, kept ``unseen`` from a relaxed 0.5 → 4.5 kg
   but let its second episode reach 49 mm/s instead of 27: not taken.) A sudden
   stiffening (3000 N/m in 20 ms, ``slow_sudden``) grew the band's RMS from 0.57 ε to
   2.3 ε within 30 ms of the first event; waiting 80 ms for the second step let the
   envelope reach 53 mm/s, the surge rule takes it after ~25 ms (13 mm/s).
8. **A DOF left behind gets its own step** (``sibling_fraction``). ψ is the norm over the
   active DOFs, and an event raises only those that oscillate then (mechanism 3). With x, y
   and z all stiff, the DOFs the hand does not move carry no oscillation at the first
   event, are left at ``m(0)`` and, being unstable there too, start to oscillate from rest
   later; their component alone stays below ε until it is tens of mm/s (3-DOF chart,
   2500 N/m, ``m(0)`` = 2 kg: z grew from 2 to 21 mm/s over 1 s before ψ passed ε = 0.153,
   a 9.4 mm/s residual). So while a step is held on some DOF (the stiffening is already
   detected), an active DOF still at ``m(0)`` whose component's band RMS reaches
   ``sibling_fraction · ε`` (0.15 ε, about twice the 0.01–0.07 ε a relaxed DOF carries on
   ``xyz``) starts an event on itself, after the hold-off, without waiting for ψ > ε
   (that chart cell: 3.2 mm/s; 2 kg at 3000 and 4000 N/m, 4 kg at 4000 N/m: 5.7, 9.8,
   10.6 → 0.6, 2.0, 1.0 mm/s). Its target is the largest ``m/m(0)`` a sibling holds
   (at least ``ρ``): the same arm stiffened, and ``ρ`` alone left z of the 3000 N/m,
   1 kg cell at 3 kg with x at 9 kg, growing below ε for 1.2 s (10.9 mm/s; now 0.26).
   A DOF that holds a step counts as left behind too once ``persist_time`` has passed
   since it was last raised, if it holds a smaller ratio than the largest sibling: on the
   3000 and 3500 N/m, 0.5 kg cells one DOF went to 13.5 kg and another rang on at 4.5 kg,
   0.15–0.9 ε, through the hold (5.3 and 16.1 → 1.3 and 3.1 mm/s). (Until
   ``renewal_fraction`` 0.9, only a DOF whose next ×ρ would not pass that ratio: then the
   3500 N/m, 0.25 kg cell left z at 6.75 kg ringing at 5–19 mm/s through the hold while y
   held 15 kg, a 7.97 mm/s residual; with any smaller ratio 0.91 mm/s, and the chart's
   highest residual 4.41 → 2.69 mm/s.) Such a DOF steps by at least ρ. Only within the
   dwell: once the steps decay, each DOF returns at its own rate (mechanism 5), so a smaller
   ``m/m(0)`` is no DOF left behind. On a held-out x + rz run the relaxed return took rz
   from 0.08 back to its 1 kg·m² cap this way (a 1.1 ε band spike of the hand's reversal at
   a 4.6 mm/s envelope, then mechanism 10's restore), and the robot was not back by the
   run's end, 3.8 s after the arm relaxed; within the dwell only, 1.84 s.
9. **A ringing that outlasts the step gets another one** (``persist_time``,
   ``persist_fraction``). Mechanism 6 repeats a step only for an oscillation back at its
   peak; a DOF stepped to just above its stability limit rings on, decaying slowly, with
   ψ above ε for a second or more (3-DOF chart, 3000 N/m, ``m(0)`` = 0.5 kg: y at 4.5 kg,
   band RMS 1–4 ε from 0.9 to 1.8 s, a 14 mm/s residual; 4000 N/m, 0.25 kg: y at 6.75 kg,
   51 mm/s). While a step is held, a DOF whose band RMS is still ``≥ persist_fraction · ε``
   on its own ``persist_time`` (0.3 s, about one period of the 3.6 Hz ringing) after it
   was last raised is a candidate again (residuals 5.3 and 4.3 mm/s). The time counts per
   DOF: counted from the last event on any DOF, z of the 3500 N/m, 0.25 kg cell waited
   0.78 s at 6.75 kg ringing at 2.7 ε while x and y took their steps (5.3 → 2.2 mm/s).
   Renewal candidates also need ``share_floor`` of the largest band power over all active
   DOFs, and an event restarts only the raised DOFs' peaks: in that 3000 N/m cell x, barely
   moving, was back at its own small peak while y rang, and took the step (x to 13.5 kg)
   that y needed.
10. **A decay the oscillation interrupts gives the step back** (``restore_fraction``). The
   arm's relaxation cannot be observed, so the decay may start while the arm is still stiff
   (mechanism 4): ``slow_sudden``'s first episode (1.5 s ramp, 1.5 s hold, last event at
   2.0 s) decayed 4.5 → 1.0 kg from 4.0 s at 3000 N/m, the oscillation came back and the
   event's ``ρ m`` was 3.0 kg, which rang on at 10–13 mm/s as the arm relaxed (residual
   5.1 mm/s). The step that kept that arm quiet is known (4.5 kg: 0.3 mm/s), so an event
   that starts while the step decays climbs back to at least ``restore_fraction`` (1) times
   the step held when the decay began — within eq. (22), like every climb (residual
   4.5 mm/s). The held step is forgotten once ``Δm ≤ 5 %`` of ``m(0)``: a new stiffening
   after a full return starts from ``ρ m(0)`` again.
11. **A ringing that does not decay gets another step, even below ε** (``ring_fraction``).
   A DOF stepped to just above its stability limit can ring on through the hold below ε
   and below mechanism 9's ``persist_fraction · ε`` (stability chart, x, 3500 N/m,
   ``m(0)`` = 0.5 kg: 4.5 kg, envelope 5–14 mm/s, band RMS 0.1–0.5 ε at 20 ms; x, y, z,
   4000 N/m, 2 kg: 6 kg; residuals 5.06 and 5.5 mm/s): ψ never passes ε again, so
   nothing stepped it. Within the dwell, a DOF holding a step below its cap, raised at
   least ``2 · persist_time`` ago (the average has filled since the step), whose band
   power averaged over ``persist_time`` (``slow_power``, about one period of the ringing)
   is ``≥ (ring_fraction · ε)²`` and not decaying (its 20 ms power at or above that
   average) starts an event on itself with ``ρ``. Measured averaged band RMS: 0.29–0.38 ε
   through that x cell's hold, 0.04–0.09 ε after its arm relaxed; 0.3 ε: residuals
   5.06 → 0.31 and 5.5 → 4.4 mm/s, every chart cell ≤ 4.4 mm/s. Without the "not
   decaying" test fig2's first episode went to 13.5 kg (return 3.06 s) and ``unseen``
   never returned; outside the dwell (an event on the decay) ``rz`` returned in 3.25 s
   instead of 1.74: hence both conditions, and no figure of ``compare`` moves.
12. **An oscillation that grows under a lively hand's tracking error** (``onset_fraction``).
   ψ is dominated by the slow tracking error of the hand's own motion, and ε is tuned on
   it: a livelier hand gets a higher ε (``unseen``'s three-sine hand: 0.26 against fig2's
   0.128). As an oscillation grows, its part of ψ need not add to the slow error: on
   ``unseen``'s second stiffening ψ *fell* from 0.76 ε to 0.07 ε while the envelope rose
   from 4 to 11 mm/s, and ψ passed ε only at 33 mm/s (a 49 mm/s peak, 1.10 s settle). The
   band's RMS ``sqrt(Σ p)`` (mechanism 1) is that oscillatory part alone: it rose from 0.05 ε
   to 0.44 ε over the same 50 ms. So with no step held, the band's RMS reaching
   ``onset_fraction · ε`` (0.4) is a detection too (the ``detected`` flag says so, and the
   relaxed-false-detection count sees it). Measured over every shipped calibration and
   relaxed run (after their first 5 s; 62–302 s each, five hands), the band's RMS never
   exceeded 0.148 ε — 0.4 ε keeps a factor 2.7 — while ψ itself passed ε on 0.007–0.018 %
   of their ticks, by the tuning's design. While a step is held the rule is off: there the
   band is the step's own ringing, which mechanisms 6–11 judge (counting it as a detection
   there sent ``unseen`` and ``slow_sudden`` to the 15 kg cap). ``unseen``'s second
   stiffening: 19 mm/s, settle 0.23 s, residual 1.5 mm/s; no other ``compare`` row moved
   except fig2's second stiffening (16.4 → 18.5 mm/s, settle 0.14 → 0.17 s).
13. **A decay that wakes the oscillation stops and gives the step back** (``probe_time``,
   ``wake_ratio``, ``wake_fraction``, ``wake_hold``). A stiff hold longer than the dwell
   lets the decay start while the arm is still stiff (mechanism 4): ``slow_sudden``'s first
   episode (1.5 s ramp to 3000 N/m, 1.5 s hold, last event at 2.0 s) decayed 4.5 → 1.0 kg
   from 4.0 s, the band showed the oscillation only at 4.26 s (at 1.6 kg: the decay is
   faster than the oscillation grows), ψ passed ε at 4.50 s and mechanism 10's 4.5 kg came
   with the envelope already at 10–13 mm/s (settle 2.64 s). The band can't tell that
   oscillation from a relaxed return while the inertia is falling: over every relaxed decay
   of ``compare`` the band's RMS reached 0.10–0.19 ε (0.9 ε on ``rz``) and 2–4.6 times
   its smallest since the decay began, for 70–170 ticks in a row — the same figures the
   woken oscillation had at 1.6 kg. So the decay **stops** once, for ``probe_time``
   (0.15 s), at one ``ρ`` below the held step ``S_j`` (``Δm_j = (m(0) + S_j)/ρ − m(0)``,
   the inertia the last ×ρ step started from, which the arm is known to have shaken at
   less stiffness), and watches there: a probing DOF whose band RMS reaches
   ``wake_fraction · ε`` (0.2) and ``wake_ratio`` (2) times its smallest since the decay
   began starts an event on itself back to ``S_j`` (eq. 22's rate, like every climb),
   held for ``wake_hold`` (0.3 s, about one period of the ringing) before the decay and its
   probe run again. Measured on ``slow_sudden``: the probe at 1.5 kg from 4.16 s found
   the band already at 0.13 ε (2.7 times its low), 4.5 kg back within a few ticks with the
   envelope at 3.2 mm/s, and the next probe (5.35 s, the arm relaxing) quiet: settle
   2.64 → 0.01 s, residual 4.49 → 1.58 mm/s, peak envelope after the first step 13 → 3.2
   mm/s. The probe's pause comes out of the dwell (the decay starts ``probe_time``
   earlier), so a return that wakes nothing takes as long as before: ``unseen``'s second
   return ends 0.03 s before its run does, and with the pause added to the dwell it did
   not (0.53 kg at 10 s). At a constant inertia the relaxed band still rose to
   0.06–0.11 ε at a probe (the hand running ahead of a robot that stopped getting
   lighter); measured with the pause added to the dwell: with ``wake_fraction`` 0.04 or
   0.06 a relaxed probe of ``slow_sudden`` woke, and with a whole dwell held after a wake
   its robot stayed heavy to the end of the run; with 0.1 its second episode's relaxed
   probe still woke once (0.107 ε), which a whole dwell turned into the same failure and
   ``wake_hold`` 0.3 s into a 2.69 s return (1.75 s without the probe). And 0.1 was too
   low for an arm the tuning never saw: on a held-out x + y run a relaxed probe at 1.5 kg
   woke at 0.19 ε (envelope 5 mm/s), the restored 4.5 kg made the return 3.05 s; with 0.2
   it does not wake (return 0.88 s), while ``slow_sudden``'s woken oscillation passes
   0.2 ε 30 ms after 0.1 ε (the probe at 1.5 kg, 4.17 s): settle 0.02 s either way,
   residual 1.59 → 0.90 mm/s, return 0.89 → 0.93 s; no other ``compare`` row moves.
   ``probe_time`` 0: off.
14. **A DOF at its cap takes no step, and an event that raises nothing is none.** An
   event restarts the dwell (mechanism 4), so a detection whose chosen DOFs all sit at
   ``max_inertia`` would hold the robot heavy without making it any heavier. On a held-out
   y + rz run (300 → 2500 N/m and 5 → 50 N·m/rad) rz reached its 1 kg·m² cap, where its ψ
   component is a tracking error (the wrist yields to the hand, envelope 0.0–0.4 mm/s) that
   stayed at 2–4.6 ε: eleven such events in each stiff hold restarted the dwell; y, at
   13.5 kg, still held 12.5 kg when the next stiffening began 1.9 s after the arm relaxed,
   and had not returned 3.7 s after the second (the run's end). The DOFs an event chooses
   (by ``share_floor``, mechanism 3) are therefore cleared of those at their cap; if none is
   left there is no event: the dwell runs from the last step and y returned 3.15 s after
   the second relaxation; the second stiffening met a robot back at ``m(0)`` (20.6 mm/s,
   settle 0.50 s, where the still-heavy robot had given 12.5 mm/s, 0.03 s). No ``compare``
   row and no stability-chart cell moves.
15. **A heavy robot gives its top rung back sooner** (``heavy_dwell``). The dwell is a
   guess at how long the arm stays stiff, the same whatever the robot holds; but the return
   from a third rung (``ρ³ m(0)``, 13.5 kg from 0.5 kg) takes about a second longer than
   from ``ρ² m(0)`` (the decay is limited by mechanism 5 and pauses at mechanism 13's
   probe), so on held-out arms those returns missed the 3 s by 0.15–0.3 s (3.15, 3.25,
   3.29, 3.29 s on four pairs) while every 4.5 kg return made it. So while some active DOF
   holds more than ``ρ²`` times its ``m(0)`` (with the 5 % of mechanism 6) the dwell is
   ``heavy_dwell`` (1.6 s): the top rung decays 0.4 s sooner, and once the robot is back
   below ``ρ² m(0)`` the ordinary dwell holds it there until it ends. The held step of
   mechanism 10 keeps the top rung (it is the largest ``Δm`` of the dwell), so an arm still
   or again stiff gets it back: without that, a held-out y + z arm stiffening again 1.6 s
   after relaxing (3500 N/m) got 4.7 kg back instead of 13.5 and settled in 0.81 s instead
   of 0.17 s. Measured on the 8 shipped scenarios and 22 held-out pairs: those four returns
   2.08–2.98 s; returns from 13.5 kg on `y_axis` 2.57 → 2.35 s and `xyz` 2.49 → 2.22 s
   (`rz`, from its 1 kg·m² cap, 1.75 → 1.91 s); residuals within 0.6 mm/s of before
   (`xyz` 0.4 → 1.0 mm/s); runs missing a target 7 → 6 of 30, and none misses a return.
   It is sensitive: with 1.5 s a held-out ry + z return took 3.71 s, with 1.7 s h13's
   took 3.00 s (the same six misses). Neither stability chart moves (their holds end
   before it matters).

Per tick ``i`` (inputs: the admittance's ``v_i, a_i``, the measured ``ẋ_i, ẍ_i``, ``T_i``,
the sensed wrench ``F_i``)::

    r = acc_gain ⊙ (a_i − ẍ_i) + vel_gain ⊙ (v_i − ẋ_i)       ψ_i = ‖r‖       (eq. 9)
    r^hp = HP(r)                              (per DOF, 2nd-order Butterworth high-pass)
    p ← λ p + (1 − λ) (r^hp)²                                 (component power, λ = e^{−h/τ})
    B = sqrt(Σ p);  P_j = max of p_j since the last event, times Δm_j/Δm_j(event) as the
                          decay gives the step back
    C = active DOFs if Δm ≤ 5 % m(0) everywhere or (B ≥ surge_ratio · B_event and the last
        event ≥ surge_delay ago) else {j active : (p_j ≥ renewal_fraction² P_j or (j last
        raised ≥ persist_time ago and p_j ≥ (persist_fraction ε)²)) and p_j ≥ share_floor ·
        max_active p}                                                       (6, 7, 9)
    detected = (ψ_i > ε or (B ≥ onset_fraction · ε and Δm ≤ 5 % m(0) everywhere))  (12)
               and B ≥ g ε,  g = band_fraction, or max(band_fraction, wake_fraction)
               on the decay (the dwell over, a step held)                        (1, 13)
    event = detected and C ≠ ∅ and no event in the last hold_off
            (surge_delay on a surge)
    otherwise, within the dwell and after the hold-off, C = {j active : Δm_j > 5 % m(0)_j,
        m_j < m_max,j, j last raised ≥ 2 persist_time ago, p_j ≥ q_j ≥ (ring_fraction ε)²},
        event = C ≠ ∅, ρ                       (11; q: p's average over persist_time)
    otherwise, within the dwell, while some Δm_j > 5 % m(0)_j and no event in the last
    hold_off, with
    r = max_k m_k/m(0)_k over the DOFs holding a step:
        C = {j active : p_j ≥ (sibling_fraction ε)² and (Δm_j ≤ 5 % m(0)_j or (m_j/m(0)_j
            < r and j last raised ≥ persist_time ago))}, event = C ≠ ∅, ρ_j = max(ρ,
            r m(0)_j/m_j)                                                            (8)
    on an event: O = {j ∈ C : p_j ≥ share_floor · max_C p, m_j < m_max,j}, no event if
                 O = ∅ (14);  α'_j = p_j / Σ_U p on U = O ∪ {j : Δm*_j > Δm_j} (the DOFs
                 raised and those still climbing);
                 B_event = B, P_j = p_j (j ∈ O);
                 Δm*_j = max(Δm*_j, min(ρ m_j, m_max,j) − m(0)_j) for j ∈ O, and at
                 least restore_fraction · S_j if the dwell had ended                  (10)
    otherwise, during the decay, C = {j active probing : Δm_j > 5 % m(0)_j, p_j ≥ max(
        wake_ratio² q_min,j, (wake_fraction ε)²)}, event = C ≠ ∅, ρ_j = (m(0)_j + S_j)/m_j,
        and the dwell then ends after wake_hold           (13; q_min: smallest q since the
        decay began)
    b = 1 while the last event is less than ``dwell − probe_time`` ago, else β   (dwell:
          heavy_dwell while some active m_j > 1.05 ρ² m(0)_j, 15)
    Δm'_j = Δm_j − min((1 − b) Δm_j, a_r h R_d,j m_j² / |F_j|)          (decay, mechanism 5)
            (Δm'_j = Δm_j, no decay, on a tick with ψ_i ≥ quiet_fraction · ε)
    probe (13): once per decay, where this tick's decay crosses Δm_p,j = (m(0)_j + S_j)/ρ −
            m(0)_j from above, Δm'_j = Δm_p,j, held there for probe_time (Δm'_j = Δm_j while
            probing); never a rise
    s_j = clip(Δm*_j − Δm'_j, 0, min(2 α''_j E⁺ / V_j², m̄_j))                (eq. 22 bound)
          (α'' = α' renormalised over the DOFs with Δm*_j > Δm'_j)
    Δm ← Δm' + s        Δm* ← b Δm*        m = m(0) + Δm        d = R_d ⊙ m       (eq. 24–25)
    S_j ← max(S_j, Δm_j) while b = 1, kept while b < 1, 0 once Δm_j ≤ 5 % m(0)_j   (10)

with ``E = T_i − δ − ½ Σ_j max(0, m_i,j − m_i−1,j) v_i,j²`` (``v_i`` the admittance's own
velocity) and ``V_j = max(Ẋ_j, |v_i+1,j|)``, ``v_{i+1} = (m_i v_i + h F_i)/(m_i + h d_i)`` the
velocity at which the tank books this tick's increase (eq. 4 from the wrench this block reads:
:func:`drake_admittance.core.adapter.guarded_increment`). So ``½ Σ_j s_j v_i+1,j² ≤ E`` on
every tick, for any wrench: the tank never has a deficit, and no inertia rises but through
``s`` (the decay and the probe only lower ``Δm``). Without a wrench ``V_j = Ẋ_j`` or
``κ|v_i,j|``, the paper adapter's rule.

Units: inertia kg·m² or kg, damping N·m·s/rad or N·s/m, energy J, velocity rad/s or m/s,
acceleration rad/s² or m/s², times s; ψ, ε, ρ, shares dimensionless.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drake_admittance.core import _validate
from drake_admittance.core.adapter import guarded_increment


@dataclass(frozen=True)
class RobustParams:
    """Constant parameters of the ``robust`` strategy (detector and adapter in one).

    Attributes:
        nominal_inertia: ``m(0)`` [kg·m², kg] (6,), positive.
        nominal_damping: ``d(0)`` [N·m·s/rad, N·s/m] (6,), positive.
        velocity_bounds: ``Ẋ`` [rad/s, m/s] (6,), positive (eq. 6 and 22).
        acceleration_bounds: ``Ẍ`` [rad/s², m/s²] (6,), positive (eq. 7).
        max_inertia_step: ``m̄`` [kg·m², kg] (6,), positive: at most this per period (eq. 21).
        forgetting_factor: ``β ∈ (0, 1]`` per period (eq. 24), applied after the dwell.
        min_energy: tank floor ``δ`` [J], positive.
        threshold: ``ε`` of eq. (9), positive.
        period: control period ``h`` [s].
        active_dofs: six booleans; inactive DOFs never adapt and do not enter ψ.
        hold_off: events are at least this far apart [s], ≥ 0 (mechanism 1).
        step_ratio: ``ρ > 1``, the target inertia of an event is ``ρ m`` (mechanism 2).
        max_inertia: ``m_max`` [kg·m², kg] (6,), ≥ ``m(0)``: cap of the target (mechanism 2).
        component_time_constant: ``τ`` of the component power average [s], > 0 (mechanism 3).
        share_floor: an event raises DOFs with at least this share of the largest component
            power, in (0, 1] (mechanism 3).
        dwell: inertia held this long after the last event before it decays [s], ≥ 0
            (mechanism 4).
        return_acceleration: ``a_r`` [m/s²] on translational DOFs, > 0: the decay's limit
            (mechanism 5).
        return_angular_acceleration: ``a_r`` [rad/s²] on rotational DOFs, > 0 (mechanism 5).
        oscillation_band: cut-off of the components' high-pass [Hz], in (0, 1/(2h))
            (mechanisms 1 and 3).
        band_fraction: an event needs the band's RMS ≥ this · ε, ≥ 0 (mechanism 1).
        quiet_fraction: the decay pauses while ψ ≥ this · ε, > 0 (mechanism 5).
        renewal_fraction: within the dwell, a new event needs the band's RMS ≥ this · its
            RMS at the last event, ≥ 0 (mechanism 6).
        surge_ratio: a detection with the band's RMS ≥ this · its RMS at the last event
            starts an event after ``surge_delay`` instead of ``hold_off``, ≥ 1 (mechanism 7).
        surge_delay: shortest gap between events when the oscillation surges [s], ≥ 0
            (mechanism 7).
        peak_memory: ``τ_P``, time constant with which mechanism 6's peak forgets [s], > 0
            (``inf``: never).
        sibling_fraction: while a step is held, an active DOF still at ``m(0)`` with a band
            RMS ≥ this · ε starts an event on itself, ≥ 0 (0: off; mechanism 8).
        persist_time: a DOF still ringing this long after it was last raised is a candidate
            again [s], ≥ 0 (mechanism 9).
        persist_fraction: ... when its band RMS is ≥ this · ε, ≥ 0 (0: off; mechanism 9).
        restore_fraction: an event while the step decays targets at least this · the step
            held when the decay began, ≥ 0 (0: off; mechanism 10).
        ring_fraction: within the dwell, a DOF whose band RMS averaged over
            ``persist_time`` stays ≥ this · ε and does not decay gets another step, ≥ 0
            (0: off; mechanism 11).
        onset_fraction: with no step held, the band's RMS ≥ this · ε is a detection even
            while ψ ≤ ε, ≥ 0 (0: off; mechanism 12).
        probe_time: the decay stops this long once, one ``ρ`` below the held step, to
            watch the band [s], ≥ 0; it comes out of the dwell (0: off; mechanism 13).
        wake_ratio: a probing DOF wakes when its band RMS is ≥ this · its smallest since
            the decay began, ≥ 1 (mechanism 13).
        wake_fraction: ... and ≥ this · ε, ≥ 0 (mechanism 13).
        wake_hold: after a wake the held step is kept this long before the decay resumes
            [s], ≥ 0, at most the dwell (mechanism 13).
        heavy_dwell: the dwell [s] while an active DOF holds more than ``ρ²`` times its
            ``m(0)`` (a third rung), ≥ 0; 0 or ≥ ``dwell``: off (mechanism 15).
    """

    nominal_inertia: tuple
    nominal_damping: tuple
    velocity_bounds: tuple
    acceleration_bounds: tuple
    max_inertia_step: tuple
    forgetting_factor: float
    min_energy: float
    threshold: float
    period: float = 1e-3
    active_dofs: tuple = (True,) * 6
    hold_off: float = 0.08
    step_ratio: float = 3.0
    max_inertia: tuple = (1.0, 1.0, 1.0, 15.0, 15.0, 15.0)
    component_time_constant: float = 0.02
    share_floor: float = 0.5
    dwell: float = 2.0
    return_acceleration: float = 0.15
    oscillation_band: float = 3.0
    band_fraction: float = 0.15
    quiet_fraction: float = 0.75
    renewal_fraction: float = 0.9
    surge_ratio: float = 2.0
    surge_delay: float = 0.02
    return_angular_acceleration: float = 1.5
    peak_memory: float = 1.0
    sibling_fraction: float = 0.15
    persist_time: float = 0.3
    persist_fraction: float = 1.0
    restore_fraction: float = 1.0
    ring_fraction: float = 0.3
    onset_fraction: float = 0.4
    probe_time: float = 0.15
    wake_ratio: float = 2.0
    wake_fraction: float = 0.2
    wake_hold: float = 0.3
    heavy_dwell: float = 1.6
    m0: np.ndarray = field(init=False, repr=False, compare=False)
    d0: np.ndarray = field(init=False, repr=False, compare=False)
    damping_ratio: np.ndarray = field(init=False, repr=False, compare=False)
    mask: np.ndarray = field(init=False, repr=False, compare=False)
    velocity_gain: np.ndarray = field(init=False, repr=False, compare=False)
    acceleration_gain: np.ndarray = field(init=False, repr=False, compare=False)
    x_dot_bound: np.ndarray = field(init=False, repr=False, compare=False)
    m_bar: np.ndarray = field(init=False, repr=False, compare=False)
    m_max: np.ndarray = field(init=False, repr=False, compare=False)
    hold_off_ticks: int = field(init=False, repr=False, compare=False)
    surge_ticks: int = field(init=False, repr=False, compare=False)
    persist_ticks: int = field(init=False, repr=False, compare=False)
    probe_ticks: int = field(init=False, repr=False, compare=False)
    wake_hold_ticks: int = field(init=False, repr=False, compare=False)
    heavy: RobustParams | None = field(init=False, repr=False, compare=False)
    heavy_inertia: np.ndarray = field(init=False, repr=False, compare=False)
    return_gain: np.ndarray = field(init=False, repr=False, compare=False)
    returned: np.ndarray = field(init=False, repr=False, compare=False)
    dwell_ticks: int = field(init=False, repr=False, compare=False)
    power_decay: float = field(init=False, repr=False, compare=False)
    slow_decay: float = field(init=False, repr=False, compare=False)
    peak_decay: float = field(init=False, repr=False, compare=False)
    highpass: tuple = field(init=False, repr=False, compare=False)

    @classmethod
    def from_controller(cls, c) -> RobustParams:
        """From a scenario's ``controller`` section (any object with its attributes: ε,
        bounds, ``m(0), d(0)``, ``m̄``, ``δ``, ``h``, the active DOFs, and ``c.robust``
        for the rest); raises ``ValueError`` naming the argument."""
        r = c.robust
        return cls(
            c.nominal_inertia, c.nominal_damping, c.velocity_bounds, c.acceleration_bounds,
            c.max_inertia_step, r.forgetting_factor, c.min_energy, c.threshold, c.period,
            c.active_dofs, r.hold_off, r.step_ratio, r.max_inertia, r.component_time_constant,
            r.share_floor, r.dwell, r.return_acceleration, r.oscillation_band,
            r.band_fraction, r.quiet_fraction, r.renewal_fraction, r.surge_ratio,
            r.surge_delay, r.return_angular_acceleration, r.peak_memory, r.sibling_fraction,
            r.persist_time, r.persist_fraction, r.restore_fraction, r.ring_fraction,
            r.onset_fraction,
            r.probe_time, r.wake_ratio, r.wake_fraction, r.wake_hold, r.heavy_dwell,
        )  # fmt: skip

    def __post_init__(self):
        """Validates every field (one rule each) and derives the per-tick constants.

        long: one validation rule per field of a 34-field parameter set, in one place.
        """
        s = object.__setattr__
        V = _validate
        for name in (
            "nominal_inertia",
            "nominal_damping",
            "velocity_bounds",
            "acceleration_bounds",
            "max_inertia_step",
            "max_inertia",
        ):
            s(self, name, V.vector6(name, getattr(self, name)))
        beta = V.forgetting_factor("forgetting_factor", self.forgetting_factor)
        s(self, "forgetting_factor", beta)
        for name in (
            "min_energy",
            "threshold",
            "period",
            "component_time_constant",
            "return_acceleration",
            "return_angular_acceleration",
            "quiet_fraction",
        ):
            s(self, name, V.scalar(name, getattr(self, name)))
        tau_p = float(self.peak_memory) if self.peak_memory == math.inf else None
        s(self, "peak_memory", tau_p or V.scalar("peak_memory", self.peak_memory))
        fc = V.scalar("oscillation_band", self.oscillation_band)
        if not fc < 0.5 / self.period:
            raise ValueError(f"oscillation_band: must be below 1/(2h), got {fc} Hz")
        s(self, "oscillation_band", fc)
        names = ("hold_off", "dwell", "band_fraction", "renewal_fraction", "surge_delay")
        more = (
            "sibling_fraction",
            "persist_time",
            "persist_fraction",
            "restore_fraction",
            "ring_fraction",
            "onset_fraction",
            "probe_time",
            "wake_fraction",
            "wake_hold",
            "heavy_dwell",
        )
        for name in (*names, *more):
            s(self, name, V.scalar(name, getattr(self, name), allow_zero=True))
        rho = V.scalar("step_ratio", self.step_ratio)
        if not rho > 1.0:
            raise ValueError(f"step_ratio: ρ must be > 1, got {rho}")
        s(self, "step_ratio", rho)
        surge = V.scalar("surge_ratio", self.surge_ratio)
        if not surge >= 1.0:
            raise ValueError(f"surge_ratio: must be ≥ 1, got {surge}")
        s(self, "surge_ratio", surge)
        wake = V.scalar("wake_ratio", self.wake_ratio)
        if not wake >= 1.0:
            raise ValueError(f"wake_ratio: must be ≥ 1, got {wake}")
        s(self, "wake_ratio", wake)
        floor = V.scalar("share_floor", self.share_floor)
        if not floor <= 1.0:
            raise ValueError(f"share_floor: must lie in (0, 1], got {floor}")
        s(self, "share_floor", floor)
        s(self, "active_dofs", V.bools6("active_dofs", self.active_dofs))
        m0 = np.array(self.nominal_inertia)
        d0 = np.array(self.nominal_damping)
        m_max = np.array(self.max_inertia)
        if np.any(m_max < m0):
            raise ValueError(
                f"max_inertia: every component must be ≥ nominal_inertia {m0.tolist()}, "
                f"got {m_max.tolist()}"
            )
        mask = np.array(self.active_dofs, dtype=float)
        Xd = np.array(self.velocity_bounds)
        derived = {
            "m0": m0,
            "d0": d0,
            "damping_ratio": d0 / m0,
            "mask": mask,
            "velocity_gain": mask * (d0 / m0) / Xd,
            "acceleration_gain": mask / np.array(self.acceleration_bounds),
            "x_dot_bound": Xd,
            "m_bar": np.array(self.max_inertia_step),
            "m_max": m_max,
            # a_r h R_d per DOF: |Δm_j| ≤ return_gain_j m_j² / |F_j| (mechanism 5)
            "return_gain": np.where(
                np.arange(6) < 3, self.return_angular_acceleration, self.return_acceleration
            )
            * self.period
            * (d0 / m0),
            # Δm at or below this counts as back at m(0) (mechanism 6): 5 % of m(0)
            "returned": RETURNED_FRACTION * m0,
        }
        for k, a in derived.items():
            a.setflags(write=False)
            s(self, k, a)
        s(self, "hold_off_ticks", int(round(self.hold_off / self.period)))
        # mechanism 13's probe pause comes out of the dwell: a return that wakes nothing
        # takes as long as without the probe
        s(self, "dwell_ticks", int(round(max(self.dwell - self.probe_time, 0.0) / self.period)))
        s(self, "surge_ticks", int(round(self.surge_delay / self.period)))
        s(self, "persist_ticks", int(round(self.persist_time / self.period)))
        s(self, "probe_ticks", int(round(self.probe_time / self.period)))
        s(self, "wake_hold_ticks", min(int(round(self.wake_hold / self.period)), self.dwell_ticks))
        s(self, "power_decay", math.exp(-self.period / self.component_time_constant))
        # mechanism 11's slower band power, averaged over persist_time (at least one tick)
        s(self, "slow_decay", math.exp(-self.period / max(self.persist_time, self.period)))
        s(self, "peak_decay", math.exp(-self.period / self.peak_memory))  # 1.0 for inf
        # 2nd-order Butterworth high-pass by the bilinear transform (pre-warped):
        # (b0, b1, b2, a1, a2) of y = b0 x + b1 x⁻¹ + b2 x⁻² − a1 y⁻¹ − a2 y⁻²
        k = math.tan(math.pi * fc * self.period)
        n = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
        hp = (n, -2.0 * n, n, 2.0 * (k * k - 1.0) * n, (1.0 - math.sqrt(2.0) * k + k * k) * n)
        s(self, "highpass", hp)
        # mechanism 15: the same constants with the heavy robot's dwell, and the inertia
        # above which it applies [kg·m², kg] (6,): two ×ρ rungs over m(0), with the 5 % of
        # "back at m(0)"; never on an inactive DOF
        heavy = None
        if 0.0 < self.heavy_dwell < self.dwell:
            heavy = dataclasses.replace(self, dwell=self.heavy_dwell, heavy_dwell=0.0)
        s(self, "heavy", heavy)
        heavy_inertia = np.where(mask > 0, (1.0 + RETURNED_FRACTION) * rho * rho * m0, np.inf)
        heavy_inertia.setflags(write=False)
        s(self, "heavy_inertia", heavy_inertia)


class RobustState(NamedTuple):
    """State at tick ``i`` (6-vectors in kg·m²/kg, N·m·s/rad / N·s/m; ψ dimensionless):

    delta_inertia ``Δm_i``; inertia ``m_i``; damping ``d_i``; previous_inertia ``m_{i−1}``;
    target ``Δm*_i``; weights α' of the last event; power: component power ``p_i``;
    since_event: ticks since the last event (large before the first); psi, detected: ψ and
    the flag of the previous tick's inputs; events: events so far; filter1, filter2: the
    high-pass's state per DOF (transposed direct form II); event_band: the band's RMS
    ``sqrt(Σ p)`` at the last event (0 before the first); peak_power: each DOF's largest
    component power since the last event (6,; None: zeros); raised_since: ticks since
    each DOF was last raised by an event (6,; None: ``since_event`` for every DOF);
    held_step: ``Δm`` when the decay began, 0 once back at ``m(0)`` (6,; None: zeros);
    slow_power: the component power averaged over ``persist_time`` (6,; None: zeros);
    probe: mechanism 13's probe per DOF, ticks left while probing, −1 while armed (no probe
    yet in this decay), 0 once done (6,; None: −1); decay_power: the smallest
    ``slow_power`` since the decay began (6,; None: zeros).
    """

    delta_inertia: np.ndarray
    inertia: np.ndarray
    damping: np.ndarray
    previous_inertia: np.ndarray
    target: np.ndarray
    weights: np.ndarray
    power: np.ndarray
    since_event: int
    psi: float
    detected: bool
    events: int
    filter1: np.ndarray
    filter2: np.ndarray
    event_band: float = 0.0
    peak_power: np.ndarray | None = None
    raised_since: np.ndarray | None = None
    held_step: np.ndarray | None = None
    slow_power: np.ndarray | None = None
    probe: np.ndarray | None = None
    decay_power: np.ndarray | None = None


#: ``Δm ≤ RETURNED_FRACTION · m(0)`` on every DOF: no step held any more (mechanism 6) [-].
RETURNED_FRACTION = 0.05

#: ``since_event`` before any event: beyond every hold-off and dwell [ticks].
NEVER = 2**40

#: a DOF whose target exceeds its ``Δm`` by more than this fraction of ``m(0)`` is still
#: climbing (an event keeps its share of the budget); below it is rounding [-].
CLIMB_TOLERANCE = 1e-9


def _any(x) -> bool:
    """``bool(x.any())`` for a small array ``x`` (6,): on its Python list, several times
    cheaper than numpy's reduction on the per-tick path (the same truth values, NaN true)."""
    return any(x.tolist())


def _all(x) -> bool:
    """``bool(x.all())`` for a small array ``x`` (6,), as :func:`_any`."""
    return all(x.tolist())


def robust_initial_state(params: RobustParams) -> RobustState:
    """``Δm = 0``, ``m = m(0)``, ``d = d(0)``, no event yet, ψ = 0."""
    z = np.zeros(6)
    return RobustState(
        z, params.m0.copy(), params.d0.copy(), params.m0.copy(), z.copy(), z.copy(), z.copy(),
        NEVER, 0.0, False, 0, z.copy(), z.copy(),
    )  # fmt: skip


def budget(params: RobustParams, state: RobustState, weights, tank_energy, velocity,
           booking_velocity=None):  # fmt: skip
    """Largest increase per DOF this tick may spend [kg·m², kg] (6,): eq. (22) with weights
    ``weights`` and the guards of :func:`drake_admittance.core.adapter.guarded_increment`
    (previous increase still unpaid at the admittance's ``velocity`` ``v_i``; ``V_j`` the
    larger of ``Ẋ_j`` and the ``booking_velocity`` ``|v_{i+1,j}|`` at which the tank books
    this increase, or ``κ|v_i,j|`` without it), capped by ``m̄``."""
    return guarded_increment(
        state.inertia,
        state.previous_inertia,
        tank_energy,
        velocity,
        params.min_energy,
        params.x_dot_bound,
        params.m_bar,
        2.0 * params.mask * weights,
        booking_velocity=booking_velocity,
    )


def booking_velocity(params: RobustParams, state: RobustState, velocity, wrench):
    """``v_{i+1}`` [rad/s, m/s] (6,): the admittance's next velocity, at which the tank books
    this tick's increase — eq. (4) from its ``velocity`` ``v_i``, the ``wrench`` ``F_i`` it
    integrates [N·m, N] and this strategy's ``m_i, d_i`` (0 on inactive DOFs); None without a
    wrench."""
    if wrench is None:
        return None
    m, d = state.inertia, state.damping
    return params.mask * (m * velocity + params.period * wrench) / (m + params.period * d)


def event_gate(params: RobustParams, state: RobustState, power: np.ndarray, band: float):
    """Whether a detection this tick may start an event, and on which DOFs (mechanisms 1, 6
    and 7): ``(free, candidates)``, ``candidates`` (6,) booleans. ``power`` is this tick's
    component power [-] (6,), ``band`` its ``sqrt(Σ p)`` [-].

    No step held (``Δm ≤ 5 %`` of ``m(0)`` everywhere): any active DOF, after the hold-off.
    A surge (``band ≥ surge_ratio ·`` the band at the last event): any active DOF, after
    ``surge_delay``. Otherwise: the DOFs whose power is back at ``renewal_fraction²`` times
    its peak since the last event, after the hold-off."""
    p, gap = params, state.since_event
    candidates = p.mask > 0
    if no_step_held(p, state):
        return gap >= p.hold_off_ticks, candidates
    if gap >= p.surge_ticks and band >= p.surge_ratio * state.event_band:  # a surge (7)
        return True, candidates
    old = np.zeros(6) if state.peak_power is None else state.peak_power  # (6)
    renewed = power >= p.renewal_fraction**2 * old
    # mechanism 9: a ringing that outlasts ``persist_time`` at a band RMS ≥ persist_fraction · ε
    ringing = (raised_ticks(state) >= p.persist_ticks) & (
        power >= (p.persist_fraction * p.threshold) ** 2
    )
    candidates = candidates & (renewed | (ringing & (p.persist_fraction > 0.0)))
    # ... and that carry a share of the oscillation: a DOF back at its own small peak while
    # another rings does not take the step the ringing one needs
    top = float(np.where(p.mask > 0, power, 0.0).max())
    candidates = candidates & (power >= p.share_floor * top)
    return gap >= p.hold_off_ticks and _any(candidates), candidates


def band_gate(params: RobustParams, state: RobustState) -> float:
    """The band RMS [in units of ε] a detection needs (mechanism 1): ``band_fraction``, and
    on the decay (a step held, the dwell over) at least ``wake_fraction``, the level at which
    mechanism 13's probe calls the oscillation back: a relaxed decay's own band reaches
    0.10–0.19 ε, so a detection there with less is the return's tracking error."""
    p = params
    if state.since_event >= p.dwell_ticks and not no_step_held(p, state):
        return max(p.band_fraction, p.wake_fraction)
    return p.band_fraction


def no_step_held(params: RobustParams, state: RobustState) -> bool:
    """Whether every DOF is back at ``m(0)``: ``Δm ≤ 5 %`` of ``m(0)`` everywhere
    (mechanisms 6, 7 and 12)."""
    return _all(state.delta_inertia <= params.returned)


def raised_ticks(state: RobustState) -> np.ndarray:
    """Ticks since each DOF was last raised by an event (6,) (mechanisms 8 and 9)."""
    if state.raised_since is None:
        return np.full(6, float(state.since_event))
    return state.raised_since


def sibling_candidates(params: RobustParams, state: RobustState, power: np.ndarray):
    """The active DOFs a step left behind that now oscillate (mechanism 8), (6,) booleans:
    while another DOF's step is held (``Δm > 5 %`` of ``m(0)``) and no event started within
    the hold-off, within the dwell, each active DOF still at ``m(0)`` whose component's band
    RMS ``sqrt(p_j)`` [-] has reached ``sibling_fraction · ε``, and so is each DOF holding a
    smaller ``m/m(0)`` than the largest a sibling holds, once ``persist_time`` has passed
    since it was last raised; none when ``sibling_fraction`` is 0.
    ``power`` is this tick's component power [-] (6,)."""
    p = params
    none = np.zeros(6, dtype=bool)
    if p.sibling_fraction <= 0.0 or state.since_event < p.hold_off_ticks:
        return none
    if state.since_event >= p.dwell_ticks:  # the decay: DOFs return at their own rates
        return none
    held = state.delta_inertia > p.returned
    if not _any(held):
        return none
    level = (p.sibling_fraction * p.threshold) ** 2
    if not any(map(level.__le__, power.tolist())):  # (power ≥ level: on floats)
        return none  # no DOF rings at the level: the result would be all False
    ratio = state.inertia / p.m0
    top = largest_held_ratio(p, state)
    # a DOF holding a smaller step than a sibling, still ringing persist_time after the event
    lagging = held & (ratio < top * (1.0 - 1e-9))
    lagging &= raised_ticks(state) >= p.persist_ticks
    return (p.mask > 0) & (~held | lagging) & (power >= level)


def below_cap(params: RobustParams, state: RobustState) -> np.ndarray:
    """The DOFs whose inertia is below ``max_inertia`` (6,) booleans, with a relative margin
    of 1e-9 for a climb that stopped at the cap: only those can take a step (mechanisms 11
    and 14)."""
    return state.inertia < params.m_max * (1.0 - 1e-9)


def largest_held_ratio(params: RobustParams, state: RobustState) -> float:
    """The largest ``m_j / m(0)_j`` [-] over the active DOFs holding a step (``Δm_j > 5 %``
    of ``m(0)_j``), 1 when none does: the ratio mechanism 8 brings a DOF left behind to."""
    p = params
    held = (state.delta_inertia > p.returned) & (p.mask > 0)
    return float((state.inertia / p.m0)[held].max()) if _any(held) else 1.0


def ringing_candidates(params: RobustParams, state: RobustState) -> np.ndarray:
    """The DOFs whose ringing does not decay (mechanism 11), (6,) booleans: within the
    dwell and after the hold-off, each active DOF holding a step below its cap, raised at
    least ``2 · persist_time`` ago, whose band power averaged over ``persist_time``
    (``slow_power``) is ``≥ (ring_fraction · ε)²`` and no larger than its 20 ms power (not
    decaying); none when ``ring_fraction`` is 0."""
    p = params
    none = np.zeros(6, dtype=bool)
    if p.ring_fraction <= 0.0 or state.slow_power is None:
        return none
    if not p.hold_off_ticks <= state.since_event < p.dwell_ticks:
        return none
    level = (p.ring_fraction * p.threshold) ** 2
    if not any(map(level.__le__, state.slow_power.tolist())):  # (slow ≥ level: on floats)
        return none  # no DOF rings at the level: the tests below cannot pass
    held = (state.delta_inertia > p.returned) & below_cap(p, state)
    waited = raised_ticks(state) >= 2 * p.persist_ticks
    slow = state.slow_power
    steady = (state.power >= slow) & (slow >= level)
    return (p.mask > 0) & held & waited & steady


def wake_candidates(params: RobustParams, state: RobustState, power: np.ndarray):
    """The DOFs whose probe shows the oscillation the decay woke up (mechanism 13), (6,)
    booleans: each active DOF still holding a step and probing (its decay paused at the probe
    level), whose component power ``p_j`` [-] has reached ``wake_ratio²`` times the smallest
    ``slow_power`` since the decay began and ``(wake_fraction · ε)²``; none when
    ``probe_time`` is 0. ``power`` is this tick's component power [-] (6,)."""
    p = params
    none = np.zeros(6, dtype=bool)
    if p.probe_ticks <= 0 or state.probe is None or state.decay_power is None or (
        state.held_step is None
    ):  # (the initial state has none of the three)
        return none
    probing = (state.probe > 0.0) & (state.held_step > p.returned)
    if not _any(probing):
        return probing
    floor = np.maximum(p.wake_ratio**2 * state.decay_power, (p.wake_fraction * p.threshold) ** 2)
    return (p.mask > 0) & probing & (power >= floor)


def probe_level(params: RobustParams, held_step: np.ndarray) -> np.ndarray:
    """Mechanism 13's probe level ``Δm_p`` [kg·m², kg] (6,): one ``step_ratio`` below the
    held step, ``(m(0) + S_j)/ρ − m(0)``, the inertia the last ×ρ step started from."""
    return (params.m0 + held_step) / params.step_ratio - params.m0


def _probe(params: RobustParams, state: RobustState, held, decaying: bool):
    """Mechanism 13 on the decay: ``(held, probe, decay_power)``. Within the dwell the probe
    is armed (−1) and ``decay_power`` follows ``slow_power``; during the decay it keeps the
    smallest ``slow_power`` [-] (6,), a DOF whose ``held`` [kg·m², kg] (6,) reaches its probe
    level (above 5 % of ``m(0)``) stops there for ``probe_ticks``, and a probing DOF does
    not decay (its ``held`` is ``state.delta_inertia``)."""
    p = params
    n = len(held)
    probe = np.full(n, -1.0) if state.probe is None else state.probe.copy()
    low = np.zeros(n) if state.decay_power is None else state.decay_power
    slow = np.zeros(n) if state.slow_power is None else state.slow_power
    if p.probe_ticks <= 0 or not decaying or state.held_step is None:
        return held, np.full(n, -1.0), slow.copy()
    probing = probe > 0.0
    if not (_any(probing) or _any(state.held_step > p.returned)):
        return held, probe, np.minimum(low, slow)  # no step held, none probing: nothing starts
    level = probe_level(p, state.held_step)
    held = np.where(probing, state.delta_inertia, held)
    # a probe starts where this tick's decay crosses the level from above, and stops the
    # decay there: ``max(held, level)`` then lies between the new and the old ``Δm``, never
    # above the old one. A probe re-armed (by an event on another DOF) while this DOF is
    # already below its level does not start: lifting it to the level would raise the
    # inertia without the tank paying.
    start = (probe < 0.0) & (level > p.returned) & (held <= level) & (state.held_step > p.returned)
    start &= state.delta_inertia >= level
    held = np.where(start, np.maximum(held, level), held)
    probe = np.where(start, float(p.probe_ticks), np.where(probing, probe - 1.0, probe))
    return held, probe, np.minimum(low, slow)


def event_candidates(params, state, detected: bool, power: np.ndarray, band: float):
    """``(free, candidates, ρ, woke)`` of this tick: whether an event starts, on which DOFs
    (6, booleans), with which step ratio [-], and whether it is mechanism 13's wake.
    ``detected``: ψ > ε (or mechanism 12's onset) and the band's RMS ≥ :func:`band_gate` · ε
    (mechanism 1); ``power``, ``band`` as in :func:`event_gate`.
    A detection the gate lets through (mechanisms 1, 6, 7, 9) steps by ``step_ratio``;
    otherwise the DOFs a step left behind (mechanism 8) step to the largest ``m/m(0)`` a
    sibling holds, at least ``step_ratio`` (then ``ρ`` is per DOF, (6,)). ``woke`` is
    False on a tick with a detection, even one the gate held back."""
    p = params
    if detected:  # (the gate is pure: without a detection its answer is not needed)
        free, candidates = event_gate(p, state, power, band)
        if free:
            return True, candidates, p.step_ratio, False
    ring = ringing_candidates(p, state)
    if _any(ring):
        return True, ring, p.step_ratio, False
    wake = wake_candidates(p, state, power)
    if _any(wake):  # mechanism 13: back to the held step (ρ m = m(0) + S on those DOFs)
        rho = np.maximum((p.m0 + state.held_step) / state.inertia, 1.0)
        return True, wake, rho, not detected
    candidates = sibling_candidates(p, state, power)
    if not _any(candidates):
        return False, candidates, p.step_ratio, False
    top = largest_held_ratio(p, state)
    return True, candidates, np.maximum(p.step_ratio, top * p.m0 / state.inertia), False


def _held_and_slow(params: RobustParams, state: RobustState, y, dm, holding: bool):
    """Mechanism 10's held step [kg·m², kg] (6,): the largest ``Δm`` while ``holding``
    (within the dwell), kept during the decay, 0 once back at ``m(0)``; and mechanism 11's
    band power ``y²`` [-] (6,) averaged over ``persist_time``. (Within the ordinary dwell
    ``Δm`` never falls, so "largest" only matters after mechanism 15 gave a third rung back:
    the step that held the arm is still the one to restore.)"""
    p = params
    kept = np.zeros(6) if state.held_step is None else state.held_step
    kept = np.where(dm <= p.returned, 0.0, np.maximum(dm, kept) if holding else kept)
    slow = np.zeros(6) if state.slow_power is None else state.slow_power
    return kept, p.slow_decay * slow + (1.0 - p.slow_decay) * (y * y)


def _decayed(params: RobustParams, state: RobustState, b: float, psi: float, wrench):
    """``Δm'`` [kg·m², kg] (6,) after this period's decay (mechanisms 4 and 5): ``Δm`` less
    ``(1 − b) Δm``, each DOF's drop limited to ``a_r h R_d m² / |F|`` (no limit where
    ``F = 0`` or without a wrench); no decay while ``b = 1`` (the dwell) or ``ψ`` [-] ≥
    ``quiet_fraction · ε``."""
    p = params
    if not (b < 1.0 and psi < p.quiet_fraction * p.threshold):
        return state.delta_inertia.copy()
    drop = (1.0 - b) * state.delta_inertia
    if wrench is not None:
        F = np.abs(wrench)
        m = state.inertia
        limit = p.return_gain * m * m
        np.divide(limit, F, out=limit, where=F > 0.0)
        limit[F <= 0.0] = np.inf
        np.minimum(drop, limit, out=drop)
    return state.delta_inertia - drop


def raised_by_event(params: RobustParams, state: RobustState, candidates, power) -> np.ndarray:
    """The DOFs an event raises (6,) booleans: of the ``candidates`` (6, booleans), those
    holding at least ``share_floor`` of the largest candidate's band power ``power`` [-] (6,)
    (mechanism 3), less those at their cap, which take no step (mechanism 14). The share is
    taken before the cap: a DOF at its cap does not hand its step to a quieter one."""
    top = float(np.where(candidates, power, 0.0).max())  # 0: every candidate has p ≥ 0
    chosen = (power >= params.share_floor * top) & candidates
    return chosen & below_cap(params, state)


def detector_only(state: RobustState, nxt: RobustState) -> RobustState:
    """``state`` with only the detector's part of ``nxt`` taken over: ψ, the flag, the band
    filter and the component power (what ``adaptation: false`` keeps running). Everything
    the adaptation owns — ``Δm``, ``m``, ``d``, the targets, events, peaks, held step and
    probe — stays as in ``state``, so the flag is the one this detector reports at a
    constant ``m(0)``: ψ > ε with the band's RMS past its gate (a band frozen at rest would
    leave ψ > ε alone)."""
    return state._replace(
        psi=nxt.psi, detected=nxt.detected, filter1=nxt.filter1, filter2=nxt.filter2,
        power=nxt.power,
    )  # fmt: skip


def _event(params, p, state: RobustState, chosen, rho, woke: bool, power):
    """An event's ``(α', Δm*, since_event)`` (mechanisms 2, 3, 10, 13 and 15): ``params``
    the strategy's constants, ``p`` those of this tick (mechanism 15's when heavy);
    ``chosen`` (6, booleans) the DOFs it raises to ``rho`` [-] (a float or (6,)) times
    their inertia; ``woke`` whether it is mechanism 13's wake; ``power`` [-] (6,)."""
    # α' over the DOFs this event raises and those still climbing to an earlier target,
    # by their band power: a later event must not stop a climb it did not raise
    climbing = state.target - state.delta_inertia > CLIMB_TOLERANCE * p.m0
    share = chosen | climbing
    w = np.where(share, power, 0.0)
    total = float(w.sum())
    weights = w / total if total > 0.0 else share / float(share.sum())
    goal = np.minimum(rho * state.inertia, p.m_max) - p.m0
    if state.since_event >= p.dwell_ticks and state.held_step is not None:  # (10)
        back = np.minimum(p.restore_fraction * state.held_step, p.m_max - p.m0)
        goal = np.maximum(goal, back)
    target = np.where(chosen, np.maximum(state.target, goal), state.target)
    if not woke:
        return weights, target, 0
    # mechanism 13: a wake holds the step back for wake_hold only, then probes again —
    # counted against the dwell that will apply once the step is back (mechanism 15's when
    # it restores a top rung), so the hold is wake_hold either way
    q = params
    if q.heavy is not None and _any(q.m0 + target > q.heavy_inertia):
        q = q.heavy
    return weights, target, q.dwell_ticks - q.wake_hold_ticks


def _climb(p: RobustParams, state: RobustState, want, weights, tank_energy, velocity, wrench):
    """This tick's rise toward the targets [kg·m², kg] (6,): ``want = Δm* − Δm'`` where
    positive, within eq. (22)'s budget (:func:`budget`, booked at :func:`booking_velocity`)
    with the weights α' renormalised over the DOFs that still climb — a DOF that reached its
    target hands its share to the others, and Σ α ≤ 1 still holds."""
    want = np.maximum(want, 0.0)
    if not _any(want):
        return want
    climbing = want > 0.0
    climb = np.where(climbing, weights, 0.0)
    total = float(climb.sum())
    climb = climb / total if total > 0.0 else climbing / float(climbing.sum())
    v_next = booking_velocity(p, state, velocity, wrench)
    return np.minimum(want, budget(p, state, climb, tank_energy, velocity, v_next))


def robust_step(
    params: RobustParams,
    state: RobustState,
    reference_velocity: np.ndarray,
    reference_acceleration: np.ndarray,
    measured_velocity: np.ndarray,
    measured_acceleration: np.ndarray,
    tank_energy: float,
    wrench: np.ndarray | None = None,
    admittance_velocity: np.ndarray | None = None,
) -> RobustState:
    """One period; returns the state at tick ``i+1`` (see the module docstring).

    Args:
        params: constants.
        state: state at tick ``i``.
        reference_velocity: the admittance's ``v_i`` [rad/s, m/s] (6,).
        reference_acceleration: the admittance's ``a_i`` [rad/s², m/s²] (6,).
        measured_velocity: ``ẋ_i`` at E [rad/s, m/s] (6,).
        measured_acceleration: ``ẍ_i`` at E [rad/s², m/s²] (6,).
        tank_energy: ``T_i`` [J].
        wrench: sensed ``F_i`` [N·m, N] (6,), the one the admittance integrates; None: zero
            (no limit on the decay, and the budget's ``V = κ|v|`` rule above ``Ẋ``).
        admittance_velocity: the admittance's own ``v_i`` [rad/s, m/s] (6,), at which the
            tank books (None: ``reference_velocity``; they differ when the reference is
            delayed to the measurement's instant).
    """
    p = params
    if p.heavy is not None and state.since_event >= p.heavy.dwell_ticks:
        # mechanism 15: a robot held above ρ² m(0) on some DOF has the shorter dwell (the
        # two dwells agree on everything before the shorter one ends)
        if _any(state.inertia > p.heavy_inertia):
            p = p.heavy
    r = p.acceleration_gain * (reference_acceleration - measured_acceleration)
    r += p.velocity_gain * (reference_velocity - measured_velocity)
    psi = math.sqrt(float(r.dot(r)))  # .dot: the BLAS call of @ (the same bits), less overhead
    b0, b1, b2, a1, a2 = p.highpass
    y = b0 * r + state.filter1
    f1 = b1 * r - a1 * y + state.filter2
    f2 = b2 * r - a2 * y
    lam = p.power_decay
    power = lam * state.power + (1.0 - lam) * (y * y)
    since = state.since_event + 1 if state.since_event < NEVER else NEVER
    target, weights, events = state.target, state.weights, state.events
    band = math.sqrt(float(power.sum()))
    event_band = state.event_band
    peak = np.zeros(6) if state.peak_power is None else state.peak_power
    raised = np.minimum(raised_ticks(state) + 1.0, float(NEVER))
    peak = np.maximum(peak * p.peak_decay, power)  # mechanism 6's forgetting peak
    in_band = band >= band_gate(p, state) * p.threshold  # mechanism 1 (13 on the decay)
    # mechanism 12: with no step held, ψ's oscillatory part alone passing onset_fraction · ε
    # is a detection too
    onset = p.onset_fraction > 0.0 and band >= p.onset_fraction * p.threshold
    onset = onset and no_step_held(p, state)
    # what the detector reports (mechanism 1): ψ past ε with oscillatory content, or the onset
    detected = (psi > p.threshold or onset) and in_band
    free, candidates, rho, woke = event_candidates(p, state, detected, power, band)
    chosen = raised_by_event(p, state, candidates, power) if free else None
    if free and _any(chosen):  # mechanism 14: an event that raises nothing is none
        weights, target, since = _event(params, p, state, chosen, rho, woke, power)
        events += 1
        event_band = band
        peak = np.where(chosen, power, peak)  # each raised DOF's peak restarts from now
        raised = np.where(chosen, 0.0, raised)
    b = 1.0 if since < p.dwell_ticks else p.forgetting_factor
    held = _decayed(p, state, b, psi, wrench)
    held, probe, decay_power = _probe(p, state, held, b < 1.0)  # mechanism 13
    # mechanism 6's reference shrinks with the step given back: P_j ← P_j Δm'_j / Δm_j
    giving = (held < state.delta_inertia) & (state.delta_inertia > 0.0)
    if _any(giving):
        ratio = np.ones(6)
        np.divide(held, state.delta_inertia, out=ratio, where=giving)
        peak = peak * ratio
    v = reference_velocity if admittance_velocity is None else admittance_velocity
    dm = held + _climb(p, state, target - held, weights, tank_energy, v, wrench)
    m = p.m0 + dm
    kept, slow = _held_and_slow(p, state, y, dm, b == 1.0)
    return RobustState(
        dm, m, p.damping_ratio * m, state.inertia, b * target, weights, power, since, psi,
        detected, events, f1, f2, event_band, peak, raised, kept, slow, probe, decay_power,
    )  # fmt: skip
