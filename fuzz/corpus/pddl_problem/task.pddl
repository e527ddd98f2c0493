; a comment
(define (problem Task)
(:domain turtlebot_demo)
(:objects
    kenny - robot
    wp0 wp1 - waypoint
    order_0 order_1 - order)
(:init
    (robot_at kenny wp0)
    (= (distance wp0 wp1) 2.5)
    (= (order_complete order_0) 0)
    (part_of dougnut_1 order_0)
    (not (inspected dougnut_1)))
(:goal (and (>= (order_complete order_0) 1) (or (robot_at kenny wp1) (not (robot_at kenny wp0)))))
(:metric minimize (total-time)))
