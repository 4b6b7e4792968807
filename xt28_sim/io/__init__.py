"""What runs write and read: rosbag2 bags (MCAP writer, reader of any rosbag2 bag, CDR), a run's
bag, output folders."""
