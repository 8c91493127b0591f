# One conflict event of drs_ros (docs/conflicts.md): an ordered pair of road users whose surrogate measures
# crossed a threshold. Times are the assessed frames' header stamps in seconds; the extremes are those of the
# event so far while it is open.

uint8 REAR_END = 0
uint8 LANE_CHANGE = 1
uint8 CROSSING = 2
uint8 PEDESTRIAN = 3
uint8 CYCLIST = 4

uint8 OPEN = 0
uint8 CLEAR = 1
uint8 TRACK_LOST = 2
uint8 TRACK_RESET = 3
uint8 END_OF_INPUT = 4
uint8 INPUT_LOST = 5

uint32 ego_id                  # the road user on the collision course (the follower of a rear-end pair)
uint32 foe_id
uint8 type                     # REAR_END, LANE_CHANGE or CROSSING by SSAM's rule on the angle; PEDESTRIAN or
                               # CYCLIST where one takes part (the pedestrian is never the ego)
uint8 ego_class                # the road users' classes: 0 unknown, 1 car, 2 truck, 3 motorcycle, 4 pedestrian,
uint8 foe_class                # 5 bicycle
float64 t_begin                # s: first frame in conflict
float64 t_end                  # s: last frame in conflict (so far)
float64 min_ttc                # s, +inf if no TTC was measured
float64 t_min_ttc              # s, NaN if none
float64 max_drac               # m/s^2
float64 t_max_drac             # s, NaN if none
float64 pet                    # s, NaN where no paths crossed
float64 t_pet                  # s, NaN if none
float64 max_speed              # m/s: the larger speed of either vehicle
float64 delta_v                # m/s: size of the velocity difference at the minimum TTC, NaN if none
float64 max_decel              # m/s^2: the ego's strongest deceleration (>= 0)
float64 first_decel            # m/s^2: the ego's acceleration at its first braking frame, NaN if none
float64 min_advice             # m/s^2: the ego's lowest DRS advice
uint8 max_level                # the ego's highest DRS level (0 none .. 3 critical)
geometry_msgs/Point ego_position   # at the minimum TTC (the PET cell for a PET-only event)
geometry_msgs/Point foe_position   # at the minimum TTC, NaN if none
float64 angle                  # degrees between the headings
uint8 end_reason               # OPEN while open, else CLEAR, TRACK_LOST, TRACK_RESET, END_OF_INPUT or INPUT_LOST
