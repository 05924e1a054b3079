; A planning problem built from a knowledge-base snapshot (Sandy, thesis 6.2.2).
; Goal: held_by(daniele, daniele)
(define (problem sandy-task)
  (:domain sandy)
  (:objects
    approach_affordance follow_affordance handover_affordance pick_affordance - affordance
    daniele - person
    platform_a platform_b platform_c - platform
  )
  (:init
    (robot_at platform_c)
    (hand_empty)
    (person_at daniele daniele)
  )
  (:goal (and
    (held_by daniele daniele)
  ))
)
