//! Inverse kinematics: joint positions that put the tip at a target pose.

pub mod closed_form;
