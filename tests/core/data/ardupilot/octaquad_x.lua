-- Written in the form of ArduPilot's OCTAQUAD X frame (AP_MotorsMatrix): four arms with a coaxial
-- pair each, motors 1-4 on top, 5-8 below.
local CW, CCW = -1, 1
local function add_motor(motor_num, angle_degrees, yaw_factor, testing_order)
    MotorsMatrix:add_motor_raw(motor_num, math.cos(math.rad(angle_degrees + 90)),
                               math.cos(math.rad(angle_degrees)), yaw_factor, testing_order)
end
add_motor(0,   45, CCW, 1) -- top front right
add_motor(1,  -45, CW,  7) -- top front left
add_motor(2, -135, CCW, 5) -- top back left
add_motor(3,  135, CW,  3) -- top back right
add_motor(4,  -45, CCW, 8) -- bottom front left
add_motor(5,   45, CW,  2) -- bottom front right
add_motor(6,  135, CCW, 4) -- bottom back right
add_motor(7, -135, CW,  6) -- bottom back left
assert(MotorsMatrix:init(8), "Failed to init MotorsMatrix")
motors:set_frame_string("OCTAQUAD X")
