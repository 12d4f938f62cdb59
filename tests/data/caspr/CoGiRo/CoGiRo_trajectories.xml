<?xml version="1.0" encoding="utf-8"?>
<!-- Written for cdpr_fast's tests in the XML format of CASPR (darwinlau/CASPR, BSD-3-Clause):
     not a copy of a CASPR file. Trajectories of the CoGiRo model of this folder: linear, cubic (with translational
     rates at a point) and quintic splines, relative and absolute times. -->
<trajectories>
    <joint_trajectories>
        <linear_spline_trajectory id="line" time_definition="relative" time_step="0.05">
            <points>
                <point>
                    <q>0 0 2 0 0 0</q>
                </point>
                <point time="1.5">
                    <q>1.0 -0.5 2.5 0.2 -0.1 0.3</q>
                </point>
                <point time="2.0">
                    <q>-1.0 0.5 2.0 -0.3 0.2 0.1</q>
                </point>
            </points>
        </linear_spline_trajectory>
        <cubic_spline_trajectory id="cubic" time_definition="absolute" time_step="0.01">
            <points>
                <point>
                    <q>-3.0 -1.0 2.0 -0.5 0.2 0.3</q>
                    <q_dot>0 0 0 0 0 0</q_dot>
                </point>
                <point time="2.0">
                    <q>2.0 -3.0 4.0 0.2 -0.1 0.1</q>
                    <q_dot>0.5 0.2 -0.1 0 0 0</q_dot>
                </point>
                <point time="4.0">
                    <q>4.0 2.0 3.0 0.5 0.2 -0.2</q>
                    <q_dot>0 0 0 0 0 0</q_dot>
                </point>
            </points>
        </cubic_spline_trajectory>
        <quintic_spline_trajectory id="quintic" time_definition="relative" time_step="0.01">
            <points>
                <point>
                    <q>0.0 2.0 1.0 -0.2 0.2 -0.3</q>
                    <q_dot>0 0 0 0 0 0</q_dot>
                    <q_ddot>0 0 0 0 0 0</q_ddot>
                </point>
                <point time="2.0">
                    <q>2.0 -3.0 3.0 0.5 -0.1 -0.1</q>
                    <q_dot>0.3 0 0 0 0 0</q_dot>
                    <q_ddot>0.1 0 0 0 0 0</q_ddot>
                </point>
                <point time="2.0">
                    <q>-4.0 1.0 2.0 0.1 0.2 0.5</q>
                    <q_dot>0 0 0 0 0 0</q_dot>
                    <q_ddot>0 0 0 0 0 0</q_ddot>
                </point>
            </points>
        </quintic_spline_trajectory>
    </joint_trajectories>
</trajectories>
