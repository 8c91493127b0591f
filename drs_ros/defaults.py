"""Defaults shared across drs_ros: one place for each (a value written twice drifts)."""

# The car assumed where a source gives no size (OpenACC platoons, CAMs with an unavailable size, imported
# pairs without one, the safety properties' and figures' cars): a mid-size passenger car.
CAR_LENGTH_M = 4.5
CAR_WIDTH_M = 1.8
