<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="wams/pmu">
      <qos><reliability><kind>RELIABLE</kind></reliability>
    </data_writer>
  </profiles>
</dds>
