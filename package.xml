<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>xt28</name>
  <version>0.1.0</version>
  <description>
    Open tool chain for designing, optimising and deploying pendulum-arm suspension control on the
    XT28 six-wheeled forwarder: pybullet plant, EGH/L-EGH controllers, ISO 2631-1 ride metrics,
    terrain-friendliness metrics and NSGA-II optimisation as a ROS 2 node graph.
  </description>
  <maintainer email="xt28-dev@users.noreply.github.com">xt28 developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- No rosdep key exists for mcap, pymoo, distributed (Dask), zstandard, lz4, foxglove-sdk or
       cantools, and Debian's python3-can (4.1) is older than the python-can 4.6 needed:
       README.md, "On a machine with ROS 2 Jazzy from apt", says how to install them. -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>urdfdom_py</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
