@<?xml version="1.0"?>
<CycloneDDS><Domain id="any"><General><AllowMulticast>false</AllowMulticast></General></Domain></CycloneDDS>
