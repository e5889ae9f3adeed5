<?xml version="1.0" encoding="UTF-8"?>
<!--
  pilesafe's DDS Security governance (OMG DDS Security 1.1, Fast DDS builtin plugins), for
  every domain. make_identities.sh signs it with the cell's CA (governance.p7s).
  - Only participants with a certificate of the cell's CA join (no unauthenticated ones), and
    only with signed permissions (join access control).
  - Discovery and liveliness are encrypted.
  - Sensor clouds are signed (AES-GMAC: nobody without a key can inject or alter them), not
    encrypted: they are large, frequent and tell nothing about the decision.
  - Every other topic (detections, refined objects, graphs, candidates, cell events, truth,
    health, mountings) is encrypted with AES-GCM, its metadata included.
  - Reading and writing every topic needs a permission (permissions_<identity>.p7s).
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>rt/pilesafe/*/points</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
