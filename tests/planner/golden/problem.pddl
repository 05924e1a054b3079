; A planning problem built from a knowledge-base snapshot (Sandy, thesis 6.2.2).
; Goal: held_by(sd1, daniele)
(define (problem sandy-task)
  (:domain sandy)
  (:objects
    box_1 - box
    cup_2 - cup
    platform_a platform_b platform_c - platform
    daniele - researcher
    start - room
    sd1 - slotted_screwdriver
  )
  (:init
    (robot_at start)
    (on box_1 platform_c)
    (on cup_2 platform_b)
    (hand_empty)
    (maybe_on sd1 platform_a)
    (person_at daniele platform_c)
    (portable cup_2)
    (portable sd1)
    (can_contain box_1)
  )
  (:goal (and
    (held_by sd1 daniele)
  ))
)
