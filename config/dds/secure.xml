<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS profile for Vantage with DDS Security: loopback as config/dds/loopback.xml, and
  every participant authenticated (PKI-DH), access-controlled (signed permissions) and encrypted
  (AES-GCM). Make the files with `vantage security init DIR` (docs/robot_io.md, "Security"), then
  give each process its identity:
    CYCLONEDDS_URI=file://<repo>/config/dds/secure.xml
    VANTAGE_DDS_SECURITY_DIR=DIR (absolute)
    VANTAGE_DDS_IDENTITY=controller | sim_robot | viewer
  An unset variable makes participant creation fail with the message given below. The plugins
  are Debian's (libddsc0debian); VANTAGE_DDS_SECURITY_PLUGINS names another folder.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Security>
      <Authentication>
        <Library path="${VANTAGE_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${VANTAGE_DDS_SECURITY_DIR:?set VANTAGE_DDS_SECURITY_DIR to the folder of vantage security init}/ca.pem</IdentityCA>
        <IdentityCertificate>file:${VANTAGE_DDS_SECURITY_DIR:?set VANTAGE_DDS_SECURITY_DIR to the folder of vantage security init}/${VANTAGE_DDS_IDENTITY:?set VANTAGE_DDS_IDENTITY to controller, sim_robot or viewer}.pem</IdentityCertificate>
        <PrivateKey>file:${VANTAGE_DDS_SECURITY_DIR:?set VANTAGE_DDS_SECURITY_DIR to the folder of vantage security init}/${VANTAGE_DDS_IDENTITY:?set VANTAGE_DDS_IDENTITY to controller, sim_robot or viewer}.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="${VANTAGE_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${VANTAGE_DDS_SECURITY_DIR:?set VANTAGE_DDS_SECURITY_DIR to the folder of vantage security init}/ca.pem</PermissionsCA>
        <Governance>file:${VANTAGE_DDS_SECURITY_DIR:?set VANTAGE_DDS_SECURITY_DIR to the folder of vantage security init}/governance.p7s</Governance>
        <Permissions>file:${VANTAGE_DDS_SECURITY_DIR:?set VANTAGE_DDS_SECURITY_DIR to the folder of vantage security init}/permissions_${VANTAGE_DDS_IDENTITY:?set VANTAGE_DDS_IDENTITY to controller, sim_robot or viewer}.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="${VANTAGE_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
