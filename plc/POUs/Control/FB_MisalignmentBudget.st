(* How much misalignment the centring may command, from the present forces
   (brief 2): the bounds LimitPositive_mm / LimitNegative_mm of dxi_ref.
   Model: the belt law of brief 3.4 with both edges taut, stiffness
   K = Bench.BeltStiffness_N_per_mm, and the split of FB_ControlLogic
   (each piston moves by half of dxi_ref, in opposite directions). A
   positive dxi_ref = d then adds K d / 12 to the external thrust and takes
   K d / 12 from the internal one; the tension at the external edge,
   2 F_e - F_i (its stress times the belt section), grows by K d / 4 and
   the internal edge's falls by as much (and symmetrically). The forces at
   the base point (both pistons at their minimum-tension positions) come
   from the present estimates minus the present travels' share, so the
   bound does not move with dxi_ref itself. The budget of one direction
   is the smallest of
     thrust:      F_base + K d / 12 <= ThrustBudget_N (FB_SupplyEstimate:
                  what the supply reaching the cylinders can push)
     stress:      sigma_b + sigma_cf + (2 F_base - F_other + K d / 4) / A
                  <= Bench.ProofStress_MPa - Bench.StressMargin_MPa
     taut edge:   (2 F_other - F_base - K d / 4) / A >= Bench.EdgeMinStress_MPa
                  (the retreating side's edge never goes slack)
   sigma_cf = rho v^2 at the present belt speed, and at most
   Bench.MisalignmentLimit_mm. A direction with no budget left gets 0.
   Fail-safe: while the force estimates are invalid the last limits are
   kept (centring is frozen then anyway); they start at 0. *)
FUNCTION_BLOCK FB_MisalignmentBudget
VAR_INPUT
  ForceExt_N : REAL; (* estimated thrust, external [N] *)
  ForceInt_N : REAL; (* estimated thrust, internal [N] *)
  ForcesValid : BOOL; (* both estimates valid *)
  PositionExt_mm : REAL; (* measured position, external [mm] *)
  PositionInt_mm : REAL; (* measured position, internal [mm] *)
  XiMinExt_mm : REAL; (* minimum-tension position, external [mm] *)
  XiMinInt_mm : REAL; (* minimum-tension position, internal [mm] *)
  Speed_rpm : REAL; (* roller speed [rpm] *)
  ThrustBudget_N : REAL; (* highest thrust a command may ask of one cylinder [N] *)
END_VAR
VAR_OUTPUT
  LimitPositive_mm : REAL; (* largest dxi_ref (external advances) [mm] *)
  LimitNegative_mm : REAL; (* largest -dxi_ref (internal advances) [mm] *)
  StressExt_MPa : REAL; (* present total stress at the external edge [MPa] *)
  StressInt_MPa : REAL; (* present total stress at the internal edge [MPa] *)
  CentrifugalStress_MPa : REAL; (* rho v^2 at the present speed [MPa] *)
END_VAR
VAR
  Bench : ST_BenchParameters; (* belt and cylinder data *)
  TravelExt_mm : REAL; (* present position from the minimum, external [mm] *)
  TravelInt_mm : REAL; (* present position from the minimum, internal [mm] *)
  BaseExt_N : REAL; (* external thrust with both at their minimum [N] *)
  BaseInt_N : REAL; (* internal thrust with both at their minimum [N] *)
  BeltSpeed_m_s : REAL; (* belt speed [m/s] *)
  EdgeAllowance_N : REAL; (* largest tight-side edge force (2 F - F_other) [N] *)
  EdgeFloor_N : REAL; (* smallest edge force (2 F - F_other) of the retreating side [N] *)
  Positive_mm : REAL; (* budget of a positive dxi_ref [mm] *)
  Negative_mm : REAL; (* budget of a negative dxi_ref [mm] *)
END_VAR
VAR CONSTANT
  THIRD : REAL := 0.33333333; (* own-edge share of the belt law *)
  SIXTH : REAL := 0.16666667; (* other-edge share of the belt law *)
  THRUST_PER_DXI : REAL := 0.083333333; (* thrust change per K and mm of dxi_ref: 1/12 *)
  EDGE_PER_DXI : REAL := 0.25; (* edge force change per K and mm of dxi_ref: 1/4 *)
  EDGE_WEIGHT : REAL := 2.0; (* weight of the own thrust in the edge force 2 F - F_other *)
  PI : REAL := 3.14159265; (* circumference per diameter *)
  SECONDS_PER_MIN : REAL := 60.0; (* unit conversion *)
  PA_PER_MPA : REAL := 1.0E6; (* unit conversion *)
END_VAR

BeltSpeed_m_s := Speed_rpm / SECONDS_PER_MIN * PI * Bench.RollerDiameter_m;
CentrifugalStress_MPa := Bench.BeltDensity_kg_m3 * BeltSpeed_m_s * BeltSpeed_m_s / PA_PER_MPA;
IF NOT ForcesValid THEN
  RETURN;
END_IF;

StressExt_MPa := Bench.BendingStress_MPa + CentrifugalStress_MPa
  + (EDGE_WEIGHT * ForceExt_N - ForceInt_N) / Bench.BeltSection_mm2;
StressInt_MPa := Bench.BendingStress_MPa + CentrifugalStress_MPa
  + (EDGE_WEIGHT * ForceInt_N - ForceExt_N) / Bench.BeltSection_mm2;

TravelExt_mm := PositionExt_mm - XiMinExt_mm;
TravelInt_mm := PositionInt_mm - XiMinInt_mm;
BaseExt_N := ForceExt_N - Bench.BeltStiffness_N_per_mm * (THIRD * TravelExt_mm + SIXTH * TravelInt_mm);
BaseInt_N := ForceInt_N - Bench.BeltStiffness_N_per_mm * (SIXTH * TravelExt_mm + THIRD * TravelInt_mm);
EdgeAllowance_N := (Bench.ProofStress_MPa - Bench.StressMargin_MPa - Bench.BendingStress_MPa
  - CentrifugalStress_MPa) * Bench.BeltSection_mm2;
EdgeFloor_N := Bench.EdgeMinStress_MPa * Bench.BeltSection_mm2;

Positive_mm := MIN(MIN((ThrustBudget_N - BaseExt_N) / (THRUST_PER_DXI * Bench.BeltStiffness_N_per_mm),
  (EdgeAllowance_N - (EDGE_WEIGHT * BaseExt_N - BaseInt_N)) / (EDGE_PER_DXI * Bench.BeltStiffness_N_per_mm)),
  ((EDGE_WEIGHT * BaseInt_N - BaseExt_N) - EdgeFloor_N) / (EDGE_PER_DXI * Bench.BeltStiffness_N_per_mm));
Negative_mm := MIN(MIN((ThrustBudget_N - BaseInt_N) / (THRUST_PER_DXI * Bench.BeltStiffness_N_per_mm),
  (EdgeAllowance_N - (EDGE_WEIGHT * BaseInt_N - BaseExt_N)) / (EDGE_PER_DXI * Bench.BeltStiffness_N_per_mm)),
  ((EDGE_WEIGHT * BaseExt_N - BaseInt_N) - EdgeFloor_N) / (EDGE_PER_DXI * Bench.BeltStiffness_N_per_mm));
LimitPositive_mm := LIMIT(0.0, Positive_mm, Bench.MisalignmentLimit_mm);
LimitNegative_mm := LIMIT(0.0, Negative_mm, Bench.MisalignmentLimit_mm);
END_FUNCTION_BLOCK
