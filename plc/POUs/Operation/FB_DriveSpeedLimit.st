(* The speed the belt drive may reach (an output to the drive, which takes
   the smaller of it and the operator's set-point): how the application
   degrades instead of tripping when it cannot yet, or cannot at all, hold
   the belt straight.
     - nothing learned (FB_MisalignmentLearning): the learning speed,
       LEARN_SPEED_KM_H, until the zero-drift misalignment is learned;
     - the centring at its budget (thrust, stress, taut edge, 4 mm) with
       the belt more than HOLD_ERROR_MM off its reference: the speed it
       had then is held (the belt walks in proportion to the speed) until
       the belt is back within RELEASE_ERROR_MM and the command inside its
       limits;
     - the belt more than REFUSE_ERROR_MM off with the command at its
       budget (REFUSE_LEARNING_ERROR_MM while learning: at the learning
       speed an unreachable belt walks some mm/s, and the drive needs about
       a second to stop), or a learned zero-drift point outside the budget: the belt
       cannot be held straight; Refused, and the speed is brought to 0.
       The refusal stays until a new tensioning or a belt change (Reset).
   Not tensioned: 0. No trip comes from here: the fault monitor's lateral
   window (5 mm) stays the protection of last resort. *)
FUNCTION_BLOCK FB_DriveSpeedLimit
VAR_INPUT
  Tensioned : BOOL; (* TENSIONED with the tension stored *)
  Reset : BOOL; (* a new tensioning or a belt change: a refusal is withdrawn *)
  Learned : BOOL; (* the zero-drift misalignment is learned *)
  Running : BOOL; (* the centring runs *)
  Saturated : BOOL; (* the centring command sits at a limit *)
  OutOfReach : BOOL; (* the learned zero-drift point lies outside the budget *)
  BeltError_mm : REAL; (* belt reference - position, filtered [mm] *)
  Speed_rpm : REAL; (* roller speed [rpm] *)
END_VAR
VAR_OUTPUT
  Limit_rpm : REAL; (* the drive's speed limit [rpm], >= 0 *)
  Learning : BOOL; (* held at the learning speed *)
  Holding : BOOL; (* speed held: centring at its budget *)
  Refused : BOOL; (* the belt cannot be held straight: stopped *)
END_VAR
VAR
  Bench : ST_BenchParameters; (* roller diameter *)
  HeldSpeed_rpm : REAL; (* speed held while Holding [rpm] *)
  RefuseError_mm : REAL; (* the refusal's error threshold in force [mm] *)
END_VAR
VAR CONSTANT
  LEARN_SPEED_KM_H : REAL := 12.0; (* belt speed while learning: above the centring's 10 km/h [km/h] *)
  FULL_SPEED_RPM : REAL := 1000.0; (* the drive's set-point range: no limit [rpm] *)
  HOLD_ERROR_MM : REAL := 0.5; (* belt this far off at the budget: hold the speed [mm] *)
  RELEASE_ERROR_MM : REAL := 0.25; (* back this close: release the speed [mm] *)
  REFUSE_ERROR_MM : REAL := 1.0; (* belt this far off at the budget: out of reach [mm] *)
  REFUSE_LEARNING_ERROR_MM : REAL := 0.5; (* the same while learning [mm] *)
  KM_H_PER_M_S : REAL := 3.6; (* unit conversion *)
  SECONDS_PER_MIN : REAL := 60.0; (* unit conversion *)
  PI : REAL := 3.14159265; (* roller circumference per diameter *)
END_VAR

IF Reset THEN
  Refused := FALSE;
  Holding := FALSE;
END_IF;
IF Learned THEN
  RefuseError_mm := REFUSE_ERROR_MM;
ELSE
  RefuseError_mm := REFUSE_LEARNING_ERROR_MM;
END_IF;
IF Tensioned AND (OutOfReach OR (Running AND Saturated AND (ABS(BeltError_mm) > RefuseError_mm))) THEN
  Refused := TRUE;
END_IF;
IF NOT Tensioned OR Refused THEN
  Holding := FALSE;
ELSIF NOT Holding AND Running AND Saturated AND (ABS(BeltError_mm) > HOLD_ERROR_MM) THEN
  Holding := TRUE;
  HeldSpeed_rpm := ABS(Speed_rpm);
ELSIF Holding AND NOT Saturated AND (ABS(BeltError_mm) < RELEASE_ERROR_MM) THEN
  Holding := FALSE;
END_IF;

Learning := Tensioned AND NOT Refused AND NOT Learned;
IF NOT Tensioned OR Refused THEN
  Limit_rpm := 0.0;
ELSE
  IF Learning THEN
    Limit_rpm := LEARN_SPEED_KM_H / KM_H_PER_M_S * SECONDS_PER_MIN / (PI * Bench.RollerDiameter_m);
  ELSE
    Limit_rpm := FULL_SPEED_RPM;
  END_IF;
  IF Holding THEN
    Limit_rpm := MIN(Limit_rpm, HeldSpeed_rpm);
  END_IF;
END_IF;
END_FUNCTION_BLOCK
