#!/usr/bin/env bash
# The IDL is standard: another vendor's IDL compiler (Eclipse Cyclone DDS's
# idlc) accepts every file as it is, and the C it generates compiles. The
# ROS 2 messages (ros2_*.idl) register, for that vendor too, the type names a
# ROS 2 node uses: <package>::msg::dds_::<Type>_.
# usage: idl_other_vendor.sh IDL_DIR
set -euo pipefail
idl_dir=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for f in "$idl_dir"/*.idl; do
  idlc -I "$idl_dir" -o "$out" "$f" 2>"$out/idlc.log" || { cat "$out/idlc.log"; echo "idlc rejected $f"; exit 1; }
done
for c in "$out"/*.c; do
  cc -std=c11 -Wall -Werror -c -I "$out" "$c" -o "${c%.c}.o" || { echo "generated C of $(basename "$c") does not compile"; exit 1; }
done
ros2_types="builtin_interfaces::msg::dds_::Time_ builtin_interfaces::msg::dds_::Duration_
  std_msgs::msg::dds_::Header_ std_msgs::msg::dds_::String_
  geometry_msgs::msg::dds_::Vector3_ geometry_msgs::msg::dds_::Wrench_
  geometry_msgs::msg::dds_::WrenchStamped_ sensor_msgs::msg::dds_::JointState_
  sensor_msgs::msg::dds_::Image_ trajectory_msgs::msg::dds_::JointTrajectoryPoint_
  trajectory_msgs::msg::dds_::JointTrajectory_"
for t in $ros2_types; do
  grep -q "m_typename = \"$t\"" "$out"/ros2_*.c || { echo "idlc registers no type named $t"; exit 1; }
done
echo "$(ls "$idl_dir"/*.idl | wc -l) IDL files compiled with $(idlc -v 2>&1 | head -1)"
