// The finish step of a relaxation stage (CPU reference: the same decisions
// in relax_level_cpu, host/sampling/relax.cpp): given the sum of the
// per-subgroup partials of stage 0 (density, D_M) or stage 1 (L,
// |D^ - T^|), one invocation updates the relaxation state.
// stage 0: means of the density and of D_M. stage 1: mean of L (the
// geometric-mean normalization of W), the stop criterion
// |R|^-1 sum |D^ - T^| (paper Eq. 3 on the quad density), and the decision:
// stop on the criterion (literal mode: on the step size, as the paper
// prints), stop on the cap, stop on a stall (coarse levels: stall_window
// checks without the criterion falling below best * (1 - stall_improvement)),
// or take one more step. Once stopped, the indirect workgroup counts of the
// per-sample kernels are zeroed so that the rest of the submission
// dispatches nothing.
// Run either by sampling_finish.comp (one workgroup, its own dispatch: large
// grids) or, on small grids, by the last subgroup of the density / weights
// dispatch to store its partial (finish_if_last_subgroup: a dispatch less,
// one atomic per subgroup).
//
// The including shader declares SAMPLING_PUSH_RELAX and
//   buffer State { RelaxState state; };  buffer Partials { vec2 partials[]; };
//   buffer Indirect { uint dispatch_args[8]; };

void finish_stage(uint stage, vec2 total) {
  const vec2 mean = total / float(pc.n * pc.n);
  if (stage == 0u) {
    state.mean_density = mean.x;
    state.mean_target = mean.y;
    return;
  }
  state.mean_log_weight = mean.x;
  state.error = mean.y;
  if (state.checks == 0u) state.first_error = mean.y;
  if (state.checks == 0u || mean.y < state.best_error * (1.0 - pc.stall_improvement)) {
    state.best_error = mean.y;
    state.best_check = state.checks;
  }
  state.checks += 1u;
  uint status = 0u;
  if (pc.mode == 0u) {
    if (mean.y < pc.epsilon) status = 1u;
  } else if (state.checks > 1u && uintBitsToFloat(state.max_step_bits) < pc.step_tolerance) {
    status = 1u;
  }
  if (status == 0u && state.iterations >= pc.cap) status = 2u;
  if (status == 0u && pc.stall_window > 0u && state.checks - 1u - state.best_check >= pc.stall_window)
    status = 3u;
  if (status == 0u) {
    state.iterations += 1u;
    state.max_step_bits = 0u;
  }
  state.status = status;
  if (status != 0u) {
    // The per-sample kernels and the colour passes (relax.cpp).
    dispatch_args[0] = 0u;
    dispatch_args[4] = 0u;
  }
}

#ifdef SAMPLING_SUBGROUP_PARTIALS
// Called by every invocation (all lanes of a subgroup active) after its
// partial `sub` (the subgroupAdd of the subgroup) is known: the elected lane
// stores it and counts the subgroup in state.arrived; the subgroup that
// arrives last sums all partials (lane-strided, then subgroupAdd: a fixed
// order) and runs finish_stage. Needs State and Partials `coherent`.
void finish_if_last_subgroup(uint stage, vec2 sub) {
  const uint total_subgroups = gl_NumWorkGroups.x * gl_NumSubgroups;
  uint arrived = 0u;
  if (subgroupElect()) {
    partials[subgroup_partial_index()] = sub;
    memoryBarrierBuffer();
    arrived = atomicAdd(state.arrived, 1u) + 1u;
  }
  if (subgroupMax(arrived) != total_subgroups) return;  // only the elected lane counted
  memoryBarrierBuffer();
  vec2 mine = vec2(0.0);
  for (uint k = gl_SubgroupInvocationID; k < total_subgroups; k += gl_SubgroupSize) mine += partials[k];
  const vec2 total = subgroupAdd(mine);
  if (subgroupElect()) {
    state.arrived = 0u;
    finish_stage(stage, total);
  }
}
#endif
